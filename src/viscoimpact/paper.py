"""What the paper itself says, as constants: its citation and the ranges of validity it claims
for the asymptotes (11) and (12) (text after Eq. 12).  No solver here, so that a plot that
quotes the paper does not depend on the numerics."""

PAPER = (
    "Collision of polymer particle with rigid barrier, Inzh.-Fiz. Zh. 51(6), 909-916 (1986), "
    "Belorussian Polytechnic Institute"
)
#: paper's claimed ranges of validity (~10 %) of the asymptotes, text after Eq. (12)
PAPER_CLAIMS = {"small_beta": "K >= 0.7", "large_beta": "K <= 0.02"}
#: K at the edge of each claimed range
PAPER_BOUNDS = {"small_beta": 0.7, "large_beta": 0.02}
