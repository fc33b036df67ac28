"""Real materials in: DMA master curves, relaxation curves, Prony series, Abaqus cards, laws.

:func:`read_material` reads one file into a :class:`MaterialData` whose ``law`` is what
:func:`viscoimpact.restitution` takes (a shear :class:`~viscoimpact.Prony` series, or an
:class:`~viscoimpact.Eq10Law`); :func:`restitution_from_file` goes from the file to K, e, t_i
and the energy lost per speed in one call.  Formats (docs/your-material.md):

``master``
    DMA master curve, pyvisco's CSV: a row of names, a row of units, then numbers.  A frequency
    column ``f`` (Hz) or ``omega`` (rad/s); storage and loss moduli ``E_stor``, ``E_loss``
    (tensile) or ``G_stor``, ``G_loss`` (shear) in Pa, kPa, MPa or GPa.
``relaxation``
    Relaxation modulus: ``t`` (s) and ``E_relax`` or ``G_relax``.
``prony``
    pyvisco's Prony series: ``tau_i`` (s) and ``alpha_i`` (-) with ``E_0``/``G_0``, or ``E_i``/
    ``G_i`` with ``E_0``/``G_0`` or ``E_inf``/``G_inf`` (an index column ``i`` is ignored).
``abaqus``
    An Abaqus input with ``*ELASTIC`` (E, nu; instantaneous unless ``MODULI=LONG TERM``) and
    ``*VISCOELASTIC, TIME=PRONY`` (lines g_i, k_i, tau_i); moduli in ``modulus_unit``.
``law``
    YAML: ``law: eq10`` with ``T_s``, ``q``, ``C_Pa`` (and ``dashpot``, default true), or
    ``law: constant`` with ``G_Pa``, ``eta_Pa_s`` (approximation (7)'s two constants).

Tensile moduli become shear moduli with the Poisson ratio: G = E/(2 (1 + nu)).  A master or
relaxation curve becomes a Prony series by a non-negative least-squares fit (scipy's NNLS) of
the relative residuals on a log-spaced grid of relaxation times spanning the data
(:func:`fit_prony`); the fit's residual and the decades the data cover are recorded, and
:func:`restitution_from_file` warns, with numbers, when the impact's time scale lies outside
them.  Bad input is refused before any fit or solve with a :class:`MaterialFileError` naming the
file, line and column; doubtful input (a modulus that looks like MPa labelled Pa) is a
:class:`MaterialFileWarning`.
"""

from __future__ import annotations

import csv
import math
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .hereditary import Prony
from .ladder import Eq10Law, Restitution, restitution
from .loss_tangent import C_OMEGA, dynamic_moduli

FORMATS = ("master", "relaxation", "prony", "abaqus", "law")
#: modulus units understood, factor to Pa
MODULUS_UNITS = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9}
#: a polymer's modulus lies within these bounds (Pa); outside, the unit label is doubted
PLAUSIBLE_PA = (1e4, 1e11)
#: relaxation times per decade of the Prony fit of a curve.  pyvisco's default, 1, leaves a
#: 16 % rms residual (31 % in G(t)) on the master curve of a 3-mode series whose times fall
#: between the grid's; 5 brings it to 5e-4 (1e-3 in G(t)).  NNLS keeps only the modes it needs
#: (66 of 131 on pyvisco's 26-decade example, K within 0.8 % of the 1-per-decade fit's)
PER_DECADE = 5
#: a mode of a constant (G_i, eta_i) law: the dashpot eta_i as one mode this fast (s)
DASHPOT_LAMBDA = 1e-9


class MaterialFileError(ValueError):
    """A material file that cannot be read: the message names file, line and column."""


class MaterialFileWarning(UserWarning):
    """Doubtful material input, or an impact outside the data's time scales."""


@dataclass(frozen=True)
class MaterialData:
    """A material read from a file.

    ``law``: the shear relaxation modulus (Prony, Pa and s; or Eq10Law); ``source``: the file;
    ``format``: one of :data:`FORMATS`; ``modulus``: ``"E"`` (tensile, converted with ``nu``) or
    ``"G"``; ``nu``: the Poisson ratio (None if the file needed none and none was given);
    ``time_range``: (t_min, t_max) s the data cover (1/omega_max, 1/omega_min for a master
    curve), None for a law or series; ``fit``: the Prony fit of a curve (``residual``: rms
    relative residual, ``max_residual``, ``modes``, ``per_decade``), None otherwise;
    ``curve``: the data as shear moduli in Pa (``omega`` rad/s, ``G_stor``, ``G_loss``, or
    ``t`` s, ``G_relax``); ``notes``: what the reader assumed."""

    law: Prony | Eq10Law
    source: str
    format: str
    modulus: str
    nu: float | None
    time_range: tuple[float, float] | None = None
    fit: dict | None = None
    curve: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @property
    def decades(self) -> float | None:
        """Decades of time (or frequency) the data cover."""
        if self.time_range is None:
            return None
        return float(np.log10(self.time_range[1] / self.time_range[0]))

    def time_scale_warning(self, t_i: float) -> str | None:
        """A sentence, with numbers, if the impact of duration ``t_i`` (s) probes times outside
        the data (its frequency C_OMEGA/t_i outside a master curve's, or t_i outside a
        relaxation curve's times); None inside or for a law."""
        if self.time_range is None:
            return None
        lo, hi = self.time_range
        if self.format == "master":
            w = C_OMEGA / t_i
            wlo, whi = 1.0 / hi, 1.0 / lo
            if wlo <= w <= whi:
                return None
            off = math.log10(wlo / w) if w < wlo else math.log10(w / whi)
            return (f"{self.source}: the impact (t_i = {t_i:.3g} s, omega_i = "
                    f"{C_OMEGA:.4g}/t_i = {w:.3g} rad/s) lies {off:.2g} decades outside the "
                    f"master curve's frequencies ({wlo:.3g}-{whi:.3g} rad/s): the Prony fit "
                    "extrapolates there")
        if lo <= t_i <= hi:
            return None
        off = math.log10(lo / t_i) if t_i < lo else math.log10(t_i / hi)
        return (f"{self.source}: the impact (t_i = {t_i:.3g} s) lies {off:.2g} decades outside "
                f"the relaxation curve's times ({lo:.3g}-{hi:.3g} s): the Prony fit "
                "extrapolates there")


# --- reading CSV with a names row and a units row ---------------------------------------------


def _err(path, msg, line=None, column=None) -> MaterialFileError:
    where = str(path)
    if line is not None:
        where += f", line {line}"
    if column is not None:
        where += f", column {column}"
    return MaterialFileError(f"{where}: {msg}")


def _read_table(path: Path) -> tuple[list[str], list[str], dict[str, np.ndarray], list[int]]:
    """Names, units, columns (float arrays) and the file line of each data row."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as err:
        raise _err(path, f"not a UTF-8 text file ({err.reason} at byte {err.start})") from None
    rows = [(n + 1, r) for n, r in enumerate(csv.reader(text.splitlines()))]
    rows = [(n, [c.strip() for c in r]) for n, r in rows if any(c.strip() for c in r)]
    rows = [(n, r) for n, r in rows if not r[0].startswith("#")]  # comment lines
    if len(rows) < 3:
        raise _err(path, "needs a row of names, a row of units and at least one row of numbers")
    names, units = rows[0][1], rows[1][1]
    if len(set(names)) != len(names):
        dup = next(x for x in names if names.count(x) > 1)
        raise _err(path, f"column name {dup!r} appears twice", line=rows[0][0])
    if all(_is_number(u) for u in units if u):
        raise _err(path, "the second row must give the units of the columns (pyvisco's "
                   "two-row header: names, then units such as Hz, s, MPa); it holds numbers",
                   line=rows[1][0])
    if len(units) != len(names):
        raise _err(path, f"the units row has {len(units)} entries for {len(names)} column "
                   "names", line=rows[1][0])
    data, lines = [], []
    for n, r in rows[2:]:
        if len(r) != len(names):
            raise _err(path, f"{len(r)} fields, the header has {len(names)}", line=n)
        vals = []
        for j, c in enumerate(r):
            try:
                vals.append(float(c))
            except ValueError:
                raise _err(path, "not a number", line=n,
                           column=f"{j + 1} ({names[j]})") from None
        data.append(vals)
        lines.append(n)
    a = np.array(data, dtype=float)
    return names, units, {nm: a[:, j] for j, nm in enumerate(names)}, lines


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _col_label(names, name):
    return f"{names.index(name) + 1} ({name})"


def _check_axis(path, names, cols, lines, name, what):
    """Positive, finite, strictly increasing."""
    x = cols[name]
    col = _col_label(names, name)
    bad = np.flatnonzero(~np.isfinite(x) | (x <= 0))
    if bad.size:
        k = int(bad[0])
        raise _err(path, f"{what} must be finite and > 0; got {float(x[k])!r}", lines[k], col)
    d = np.diff(x)
    if np.any(d == 0):
        k = int(np.flatnonzero(d == 0)[0]) + 1
        raise _err(path, f"{what} {float(x[k])!r} duplicated (also on line {lines[k - 1]})",
                   lines[k], col)
    if np.any(d < 0):
        k = int(np.flatnonzero(d < 0)[0]) + 1
        raise _err(path, f"{what} must increase down the column; {float(x[k])!r} follows "
                   f"{float(x[k - 1])!r}", lines[k], col)
    return x


def _modulus_unit(path, names, units, name, line=2) -> float:
    u = units[names.index(name)]
    if u not in MODULUS_UNITS:
        raise _err(path, f"unit {u[:12]!r} of {name} not understood; one of "
                   f"{', '.join(MODULUS_UNITS)}", line, _col_label(names, name))
    return MODULUS_UNITS[u]


def _check_modulus(path, names, cols, lines, name, unit_factor, unit, positive=False):
    x = cols[name]
    col = _col_label(names, name)
    bad = np.flatnonzero(~np.isfinite(x) | ((x <= 0) if positive else (x < 0)))
    if bad.size:
        k = int(bad[0])
        need = "> 0" if positive else ">= 0"
        raise _err(path, f"{name} must be finite and {need}; got {float(x[k])!r}", lines[k], col)
    _plausible(path, name, col, x, unit_factor, unit)
    return x * unit_factor


def _plausible(path, name, col, x, factor, unit):
    pos = x[x > 0]
    if not pos.size:
        return
    lo, hi = float(pos.min()) * factor, float(pos.max()) * factor
    if hi < PLAUSIBLE_PA[0]:
        warnings.warn(MaterialFileWarning(
            f"{path}, column {col}: {name} is labelled {unit} but its values "
            f"({float(pos.min()):.3g}-{float(pos.max()):.3g} {unit}) are below "
            f"{PLAUSIBLE_PA[0]:g} Pa, soft for a polymer: MPa labelled Pa?"), stacklevel=4)
    elif lo > PLAUSIBLE_PA[1]:
        warnings.warn(MaterialFileWarning(
            f"{path}, column {col}: {name} is labelled {unit} but its values "
            f"({float(pos.min()):.3g}-{float(pos.max()):.3g} {unit}) are above "
            f"{PLAUSIBLE_PA[1]:g} Pa, stiffer than steel: Pa labelled MPa?"), stacklevel=4)


def _kind(path, names, stem_options) -> tuple[str, str]:
    """('E' or 'G', the column name) of the first of ``stem_options`` present."""
    for m in ("E", "G"):
        for s in stem_options:
            if f"{m}_{s}" in names:
                return m, f"{m}_{s}"
    want = " or ".join(f"E_{s}/G_{s}" for s in stem_options)
    raise _err(path, f"no column {want} in the names row", line=1)


def _to_shear(kind: str, nu: float | None, path) -> float:
    if kind == "G":
        return 1.0
    if nu is None:
        raise _err(path, "tensile moduli (E_...): the Poisson ratio nu is needed to convert "
                   "them to shear, G = E/(2 (1 + nu))")
    return 1.0 / (2.0 * (1.0 + nu))


def _check_nu(nu):
    if nu is None:
        return None
    ok = isinstance(nu, int | float | np.floating) and not isinstance(nu, bool)
    if not (ok and math.isfinite(nu) and 0.0 <= nu <= 0.5):
        raise MaterialFileError(f"nu (Poisson ratio) must lie in [0, 0.5]; got {nu!r}")
    return float(nu)


# --- the Prony fit --------------------------------------------------------------------------


def fit_prony(tau_grid: np.ndarray, *, omega=None, G_stor=None, G_loss=None, t=None,
              G_relax=None) -> tuple[Prony, dict]:
    """Non-negative least squares fit of a Prony series with relaxation times ``tau_grid`` (s)
    to a master curve (``omega`` rad/s, ``G_stor``, ``G_loss`` Pa) or a relaxation curve
    (``t`` s, ``G_relax`` Pa); residuals relative to each datum.  Returns the series (modes with
    zero weight dropped) and ``{"residual": rms, "max_residual", "modes", "grid"}``."""
    from scipy.optimize import nnls

    tau = np.asarray(tau_grid, float)
    if omega is not None:
        w = np.asarray(omega, float)[:, None] * tau
        A = np.vstack([np.hstack([np.ones((w.shape[0], 1)), w * w / (1 + w * w)]),
                       np.hstack([np.zeros((w.shape[0], 1)), w / (1 + w * w)])])
        b = np.concatenate([G_stor, G_loss])
    else:
        A = np.hstack([np.ones((len(t), 1)), np.exp(-np.asarray(t, float)[:, None] / tau)])
        b = np.asarray(G_relax, float)
    Aw = A / b[:, None]
    x, _ = nnls(Aw, np.ones_like(b), maxiter=50 * A.shape[1])
    keep = x[1:] > 0
    g_inf, G, lam = float(x[0]), x[1:][keep], tau[keep]
    merged = False
    if not g_inf > 0:
        if G.size < 2:
            raise MaterialFileError(
                "the Prony fit finds no equilibrium modulus (G_inf = 0: the material flows at "
                "the longest times of the data); the impact model needs a solid")
        # no plateau within the data: the slowest mode (elastic on any impact's time scale)
        # carries the equilibrium modulus
        g_inf, G, lam, merged = float(G[-1]), G[:-1], lam[:-1], True
    prony = Prony(g_inf, G, lam)
    if omega is not None:
        gp, gpp = dynamic_moduli(prony, omega)
        r1, r2 = gp / np.asarray(G_stor) - 1, gpp / np.asarray(G_loss) - 1
    else:
        r1, r2 = prony.modulus(t) / np.asarray(G_relax) - 1, np.zeros(0)
    r = np.concatenate([r1, r2])
    info = {"residual": float(np.sqrt(np.mean(r * r))), "max_residual": float(np.abs(r).max()),
            "residual_stor": float(np.sqrt(np.mean(r1 * r1))),
            "residual_loss": float(np.sqrt(np.mean(r2 * r2))) if r2.size else 0.0,
            "modes": int(G.size), "grid": int(tau.size), "slowest_as_equilibrium": merged}
    return prony, info


#: decades by which the grid of relaxation times extends beyond the data's on each side: the
#: modes just outside shape the curve at its ends (the synthetic BR master curve: rms relative
#: residual 5.5e-2 without, 1.2e-4 with 1 decade, 1.0e-7, its rounding, with 2)
EXTEND_MASTER, EXTEND_RELAXATION = 2, 1


def _tau_grid(t_lo: float, t_hi: float, per_decade: int, extend: int = 0) -> np.ndarray:
    lo, hi = math.log10(t_lo) - extend, math.log10(t_hi) + extend
    n = max(2, int(math.ceil((hi - lo) * per_decade)) + 1)
    return np.logspace(lo, hi, n)


# --- the readers ----------------------------------------------------------------------------


def _merged_note(info) -> tuple[str, ...]:
    if not info["slowest_as_equilibrium"]:
        return ()
    return ("no plateau at the longest times: the fit's slowest mode is taken as the "
            "equilibrium modulus (elastic on any impact's time scale)",)


def _read_master(path, nu, per_decade):
    names, units, cols, lines = _read_table(path)
    if "T" in names and "Set" in names:
        raise _err(path, "columns T and Set: raw frequency sweeps, not a master curve (shift "
                   "them first, e.g. with pyvisco's master.py)", line=1)
    if "f" in names:
        xname, xunit, factor = "f", "Hz", 2.0 * math.pi
    elif "omega" in names:
        xname, xunit, factor = "omega", "rad/s", 1.0
    else:
        raise _err(path, "no frequency column f (Hz) or omega (rad/s) in the names row", line=1)
    u = units[names.index(xname)]
    if u != xunit:
        raise _err(path, f"unit {u[:12]!r} of {xname} not understood; {xname} is in {xunit}",
                   2, _col_label(names, xname))
    kind, stor = _kind(path, names, ("stor",))
    loss = f"{kind}_loss"
    if loss not in names:
        raise _err(path, f"no column {loss} beside {stor}", line=1)
    f = _check_axis(path, names, cols, lines, xname, "frequency")
    uf = _modulus_unit(path, names, units, stor)
    ul = _modulus_unit(path, names, units, loss)
    s = _to_shear(kind, nu, path)
    Gp = _check_modulus(path, names, cols, lines, stor, uf, units[names.index(stor)],
                        positive=True) * s
    Gpp = _check_modulus(path, names, cols, lines, loss, ul, units[names.index(loss)],
                         positive=True) * s
    omega = f * factor
    t_lo, t_hi = 1.0 / omega[-1], 1.0 / omega[0]
    prony, info = fit_prony(_tau_grid(t_lo, t_hi, per_decade, EXTEND_MASTER), omega=omega,
                            G_stor=Gp, G_loss=Gpp)
    info["per_decade"] = per_decade
    return MaterialData(prony, str(path), "master", kind, nu, (t_lo, t_hi), info,
                        {"omega": omega, "G_stor": Gp, "G_loss": Gpp},
                        (f"{kind}' and {kind}'' from columns {stor}, {loss}"
                         + (f", shear G = E/(2(1+nu)) with nu = {nu:g}" if kind == "E" else ""),
                         f"Prony fit: NNLS on {info['grid']} relaxation times over the data's "
                         f"{t_lo:.3g}-{t_hi:.3g} s and {EXTEND_MASTER} decades beyond, "
                         f"{info['modes']} modes kept, rms relative residual "
                         f"{info['residual']:.3g}", *_merged_note(info)))


def _read_relaxation(path, nu, per_decade):
    names, units, cols, lines = _read_table(path)
    if "t" not in names:
        raise _err(path, "no time column t (s) in the names row", line=1)
    if units[names.index("t")] != "s":
        raise _err(path, f"unit {units[names.index('t')][:12]!r} of t not understood; t is in s",
                   2, _col_label(names, "t"))
    if "T" in names and "Set" in names:
        raise _err(path, "columns T and Set: raw relaxation tests, not a master curve (shift "
                   "them first)", line=1)
    kind, rel = _kind(path, names, ("relax",))
    t = _check_axis(path, names, cols, lines, "t", "time")
    G = _check_modulus(path, names, cols, lines, rel, _modulus_unit(path, names, units, rel),
                       units[names.index(rel)], positive=True) * _to_shear(kind, nu, path)
    prony, info = fit_prony(_tau_grid(t[0], t[-1], per_decade, EXTEND_RELAXATION), t=t,
                            G_relax=G)
    info["per_decade"] = per_decade
    return MaterialData(prony, str(path), "relaxation", kind, nu, (float(t[0]), float(t[-1])),
                        info, {"t": t, "G_relax": G},
                        (f"{kind}(t) from column {rel}"
                         + (f", shear G = E/(2(1+nu)) with nu = {nu:g}" if kind == "E" else ""),
                         f"Prony fit: NNLS on {info['grid']} relaxation times, {info['modes']} "
                         f"modes kept, rms relative residual {info['residual']:.3g}",
                         *_merged_note(info)))


def _read_prony(path, nu):
    names, units, cols, lines = _read_table(path)
    if "tau_i" not in names:
        raise _err(path, "no column tau_i (s) in the names row", line=1)
    if units[names.index("tau_i")] != "s":
        raise _err(path, f"unit {units[names.index('tau_i')][:12]!r} of tau_i not understood; "
                   "tau_i is in s", 2, _col_label(names, "tau_i"))
    kind = "G" if any(n.startswith("G_") for n in names) else "E"
    tau = cols["tau_i"]
    tcol = _col_label(names, "tau_i")
    bad = np.flatnonzero(~np.isfinite(tau) | (tau <= 0))
    if bad.size:
        raise _err(path, f"tau_i must be finite and > 0; got {float(tau[int(bad[0])])!r}",
                   lines[int(bad[0])], tcol)
    _, first = np.unique(tau, return_index=True)
    if first.size != tau.size:
        k = int(np.setdiff1d(np.arange(tau.size), first)[0])
        raise _err(path, f"tau_i {float(tau[k])!r} duplicated", lines[k], tcol)
    s = _to_shear(kind, nu, path)
    e0, ei, einf = f"{kind}_0", f"{kind}_i", f"{kind}_inf"

    def one(name):
        f = _modulus_unit(path, names, units, name)
        v = _check_modulus(path, names, cols, lines, name, f, units[names.index(name)],
                           positive=name != ei)
        if name != ei and np.ptp(v) > 1e-9 * abs(v[0]):
            raise _err(path, f"{name} must be the same on every row", lines[0],
                       _col_label(names, name))
        return v

    if "alpha_i" in names:
        if e0 not in names:
            raise _err(path, f"alpha_i needs the instantaneous modulus {e0}", line=1)
        a = cols["alpha_i"]
        acol = _col_label(names, "alpha_i")
        bad = np.flatnonzero(~np.isfinite(a) | (a < 0))
        if bad.size:
            raise _err(path, f"alpha_i must be finite and >= 0; got {float(a[int(bad[0])])!r}",
                       lines[int(bad[0])], acol)
        if a.sum() > 1 + 1e-9:
            raise _err(path, f"the alpha_i sum to {a.sum():.9g} > 1: a negative equilibrium "
                       "modulus E_inf = E_0 (1 - sum alpha_i)", column=acol)
        E0 = one(e0)[0]
        Gk, ginf = a * E0, E0 * (1 - a.sum())
        if ginf <= 1e-9 * E0:
            # pyvisco scales the alpha_i to sum 1 when its fit overshoots (E_inf = 0)
            k = int(np.argmax(tau))
            warnings.warn(MaterialFileWarning(
                f"{path}, column {acol}: the alpha_i sum to 1 (E_inf = 0, as pyvisco writes "
                f"when its fit overshoots): the slowest term (tau_i = {tau[k]:.3g} s, elastic "
                "on any impact's time scale) is taken as the equilibrium modulus"), stacklevel=3)
            ginf = Gk[k]
            tau, Gk = np.delete(tau, k), np.delete(Gk, k)
    elif ei in names:
        Gk = one(ei)
        if e0 in names:
            ginf = one(e0)[0] - Gk.sum()
            if not ginf > 0:
                raise _err(path, f"sum of {ei} ({Gk.sum():.6g} Pa) >= {e0}: no equilibrium "
                           "modulus", column=_col_label(names, ei))
        elif einf in names:
            ginf = one(einf)[0]
        else:
            raise _err(path, f"{ei} needs {e0} or {einf}", line=1)
    else:
        raise _err(path, f"no column alpha_i or {ei} in the names row", line=1)
    order = np.argsort(tau)
    return MaterialData(Prony(float(ginf * s), Gk[order] * s, tau[order]), str(path), "prony",
                        kind, nu, None, None, {},
                        (f"{tau.size} Prony terms"
                         + (f", shear G = E/(2(1+nu)) with nu = {nu:g}" if kind == "E" else ""),))


_KEYWORD = re.compile(r"^\s*\*(?!\*)\s*([A-Za-z][A-Za-z ]*?)\s*(?:,(.*))?$")


def _read_abaqus(path, nu, modulus_unit):
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as err:
        raise _err(path, f"not a UTF-8 text file ({err.reason} at byte {err.start})") from None
    if modulus_unit not in MODULUS_UNITS:
        raise MaterialFileError(f"modulus_unit {modulus_unit!r} not understood; one of "
                                f"{', '.join(MODULUS_UNITS)}")
    blocks, cur = [], None
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("**"):
            continue
        m = _KEYWORD.match(line)
        if m:
            opts = {}
            for part in (m.group(2) or "").split(","):
                if part.strip():
                    k, _, v = part.partition("=")
                    opts[k.strip().upper()] = v.strip().upper()
            cur = [m.group(1).upper(), opts, n, []]
            blocks.append(cur)
        elif cur is not None:
            cur[3].append((n, line))
    elastic = [b for b in blocks if b[0] == "ELASTIC"]
    visco = [b for b in blocks if b[0] == "VISCOELASTIC"]
    if not elastic:
        raise _err(path, "no *ELASTIC block (the instantaneous modulus of the Prony series)")
    if not visco:
        raise _err(path, "no *VISCOELASTIC, TIME=PRONY block")
    if len(elastic) > 1 or len(visco) > 1:
        raise _err(path, "more than one *ELASTIC or *VISCOELASTIC block (one material a file)",
                   line=(elastic + visco)[1][2])
    ename, eopts, eline, erows = elastic[0]
    vname, vopts, vline, vrows = visco[0]
    if vopts.get("TIME") != "PRONY":
        raise _err(path, f"*VISCOELASTIC with TIME={vopts.get('TIME', '')!r}: only "
                   "TIME=PRONY is read", line=vline)
    if eopts.get("TYPE", "ISOTROPIC") != "ISOTROPIC":
        raise _err(path, f"*ELASTIC, TYPE={eopts['TYPE']}: only isotropic", line=eline)

    def numbers(n, line, k, what):
        parts = [p.strip() for p in line.rstrip(",").split(",")]
        if len(parts) < k:
            raise _err(path, f"{what}: {k} values expected, got {len(parts)}", line=n)
        out = []
        for j, p in enumerate(parts[:k]):
            try:
                out.append(float(p))
            except ValueError:
                raise _err(path, f"{what}: not a number", n, j + 1) from None
        return out

    if not erows:
        raise _err(path, "*ELASTIC has no data line (E, nu)", line=eline)
    n, line = erows[0]
    E, nu_file = numbers(n, line, 2, "*ELASTIC (E, nu)")
    if not (math.isfinite(E) and E > 0):
        raise _err(path, f"*ELASTIC: E must be > 0; got {E!r}", n, 1)
    if not 0.0 <= nu_file <= 0.5:
        raise _err(path, f"*ELASTIC: nu must lie in [0, 0.5]; got {nu_file!r}", n, 2)
    notes = []
    if nu is not None and abs(nu - nu_file) > 1e-12:
        warnings.warn(MaterialFileWarning(
            f"{path}, line {n}, column 2: *ELASTIC gives nu = {nu_file:g}, the impact uses "
            f"nu = {nu:g} (given); the shear modulus is converted with the file's"),
            stacklevel=3)
    factor = MODULUS_UNITS[modulus_unit]
    _plausible(path, "E", "1 (*ELASTIC E)", np.array([E]), factor, modulus_unit)
    g, k, tau = [], [], []
    for n, line in vrows:
        gi, ki, ti = numbers(n, line, 3, "*VISCOELASTIC (g_i, k_i, tau_i)")
        for j, (v, nm) in enumerate(((gi, "g_i"), (ki, "k_i"))):
            if not (math.isfinite(v) and 0 <= v < 1):
                raise _err(path, f"{nm} must lie in [0, 1); got {v!r}", n, j + 1)
        if not (math.isfinite(ti) and ti > 0):
            raise _err(path, f"tau_i must be finite and > 0; got {ti!r}", n, 3)
        if ti in tau:
            raise _err(path, f"tau_i {ti!r} duplicated", n, 3)
        g.append(gi)
        k.append(ki)
        tau.append(ti)
    if not g:
        raise _err(path, "*VISCOELASTIC has no data line (g_i, k_i, tau_i)", line=vline)
    g, k, tau = np.array(g), np.array(k), np.array(tau)
    if g.sum() >= 1:
        raise _err(path, f"the g_i sum to {g.sum():.6g} >= 1: no equilibrium modulus",
                   line=vrows[0][0], column=1)
    if np.any(np.abs(k - g) > 1e-12):
        notes.append("bulk relaxation k_i ignored: the model takes a constant nu")
    G_e = E * factor / (2.0 * (1.0 + nu_file))
    if eopts.get("MODULI") == "LONG TERM":
        G0 = G_e / (1.0 - g.sum())
        notes.insert(0, "*ELASTIC, MODULI=LONG TERM: E is the equilibrium modulus")
    else:
        G0 = G_e
        notes.insert(0, "*ELASTIC E is the instantaneous modulus")
    order = np.argsort(tau)
    law = Prony(float(G0 * (1 - g.sum())), (G0 * g)[order], tau[order])
    return MaterialData(law, str(path), "abaqus", "E", nu_file if nu is None else nu, None,
                        None, {}, tuple(notes))


def _read_law(path, nu):
    import yaml

    try:
        node = yaml.compose(path.read_text(encoding="utf-8-sig"))
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        raise _err(path, f"not YAML: {getattr(err, 'problem', err)}",
                   None if mark is None else mark.line + 1,
                   None if mark is None else mark.column + 1) from None
    if not isinstance(node, yaml.MappingNode):
        raise _err(path, "must be a mapping (law: eq10 or constant, and its parameters)")
    entries = {}
    for k, v in node.value:
        entries[k.value] = (v, k.start_mark.line + 1, v.start_mark.column + 1)
    laws = {"eq10": ("T_s", "q", "C_Pa"), "constant": ("G_Pa", "eta_Pa_s")}
    if "law" not in entries or entries["law"][0].value not in laws:
        raise _err(path, f"key law must be one of {', '.join(laws)}",
                   entries.get("law", (None, None))[1])
    name = entries["law"][0].value
    allowed = {"law", *laws[name], "dashpot"} if name == "eq10" else {"law", *laws[name]}
    for k, (_, line, _c) in entries.items():
        if k not in allowed:
            raise _err(path, f"unknown key {k!r} for law {name} (keys: {sorted(allowed)})", line)
    vals = {}
    for key in laws[name]:
        if key not in entries:
            raise _err(path, f"law {name} needs key {key}")
        v, line, col = entries[key]
        try:
            x = float(v.value)
        except (ValueError, TypeError):
            raise _err(path, f"{key} must be a number", line,
                       col) from None
        lo_ok = x >= 0 if key == "eta_Pa_s" else x > 0
        if not (math.isfinite(x) and lo_ok and (key != "q" or x < 1)):
            rng = "(0, 1)" if key == "q" else ">= 0" if key == "eta_Pa_s" else "> 0"
            raise _err(path, f"{key} must be finite and {rng}; got {x!r}", line, col)
        vals[key] = x
    if name == "eq10":
        dash = entries.get("dashpot")
        d = True if dash is None else dash[0].value.lower() in ("true", "yes", "1")
        law = Eq10Law(T=vals["T_s"], q=vals["q"], C=vals["C_Pa"], dashpot=d)
        return MaterialData(law, str(path), "law", "G", nu, None, None, {},
                            (f"Eq. (10): T = {law.T:g} s, q = {law.q:g}, C = {law.C:g} Pa",))
    G, eta = vals["G_Pa"], vals["eta_Pa_s"]
    lam = DASHPOT_LAMBDA
    law = Prony(G, [eta / lam] if eta > 0 else [0.0], [lam])
    return MaterialData(law, str(path), "law", "G", nu, None, None, {},
                        (f"constant G_i = {G:g} Pa, eta_i = {eta:g} Pa s (the dashpot as one "
                         f"mode at lambda = {lam:g} s)",))


def detect_format(path: Path) -> str:
    """The format of ``path`` from its name and first line (:data:`FORMATS`)."""
    suffix = path.suffix.lower()
    if suffix in (".inp", ".abq"):
        return "abaqus"
    if suffix in (".yaml", ".yml"):
        return "law"
    try:
        with path.open(encoding="utf-8-sig") as fh:
            head = next((ln for ln in fh if ln.strip() and not ln.startswith("#")), "")
    except UnicodeDecodeError:
        raise _err(path, "not a UTF-8 text file") from None
    names = {c.strip() for c in head.split(",")}
    if "tau_i" in names:
        return "prony"
    if names & {"E_stor", "G_stor", "E_loss", "G_loss"}:
        return "master"
    if names & {"E_relax", "G_relax"}:
        return "relaxation"
    if head.lstrip().startswith("*"):
        return "abaqus"
    raise _err(path, "format not recognised from the names row (give the format: one of "
               f"{', '.join(FORMATS)})", line=1)


def read_material(path, format: str | None = None, *, nu: float | None = None,
                  modulus_unit: str = "Pa", per_decade: int = PER_DECADE) -> MaterialData:
    """Read a material file into a shear relaxation modulus the ladder takes.

    Parameters
    ----------
    path : str or Path
        The file (formats in the module docstring and docs/your-material.md).
    format : str, optional
        One of :data:`FORMATS`; default: from the file's suffix and names row.
    nu : float, optional
        Poisson ratio in [0, 0.5]; needed for tensile (E) data, G = E/(2 (1 + nu)).
    modulus_unit : str
        Unit of the moduli of an Abaqus file (Pa, kPa, MPa, GPa); default Pa.
    per_decade : int
        Relaxation times per decade of the Prony fit of a curve (>= 1).

    Returns
    -------
    MaterialData
        ``law`` (Prony, Pa and s, or Eq10Law), with the fit and the data's time range.

    Raises
    ------
    MaterialFileError
        Naming file, line and column, before any fit.
    """
    path = Path(path)
    nu = _check_nu(nu)
    if not path.is_file():
        raise MaterialFileError(f"{path}: no such file")
    if not (isinstance(per_decade, int) and 1 <= per_decade <= 20):
        raise MaterialFileError(f"per_decade must be an integer in [1, 20]; got {per_decade!r}")
    fmt = detect_format(path) if format is None else format
    if fmt not in FORMATS:
        raise MaterialFileError(f"format {fmt!r} not known; one of {', '.join(FORMATS)}")
    if fmt == "master":
        return _read_master(path, nu, per_decade)
    if fmt == "relaxation":
        return _read_relaxation(path, nu, per_decade)
    if fmt == "prony":
        return _read_prony(path, nu)
    if fmt == "abaqus":
        return _read_abaqus(path, nu, modulus_unit)
    return _read_law(path, nu)


def material_tan_delta(material, omega, t_hint: float = 1e-3):
    """tan delta = G''/G' of a material at ``omega`` (rad/s): a Prony series in closed form, an
    Eq10Law through its Prony discretisation around ``t_hint`` (s)."""
    from .ladder import prony_of

    p = material if isinstance(material, Prony) else prony_of(material, t_hint)
    gp, gpp = dynamic_moduli(p, omega)
    return gpp / gp


def restitution_from_file(path, R: float, U0, nu: float, *, M: float | None = None,
                          rho: float | None = None, format: str | None = None,
                          tol: float = 1e-2, modulus_unit: str = "Pa",
                          per_decade: int = PER_DECADE) -> list[dict]:
    """K, e, t_i, the energy lost and tan delta at the impact's frequency, per speed, for a
    rigid ball on the material of a file, through the ladder (:func:`viscoimpact.restitution`).

    Parameters
    ----------
    path : str or Path
        Material file (:func:`read_material`).
    R : float
        Ball radius, m.
    U0 : float or sequence of float
        Impact speed(s), m/s.
    nu : float
        Poisson ratio of the material, in [0, 0.5] (also converts tensile data to shear).
    M, rho : float
        Ball mass (kg) or density (kg/m^3): exactly one.
    format, modulus_unit, per_decade
        As :func:`read_material`.
    tol : float
        Relative error allowed in K and t_i (:data:`viscoimpact.ladder.TOL_RANGE`).

    Returns
    -------
    list of dict
        Per speed: ``speed_m_s``, ``e``, ``K``, ``t_i_s``, ``energy_lost_J``,
        ``tan_delta`` (at omega = C_OMEGA/t_i), ``omega_i_rad_s``, ``level`` (the rung that
        served), ``bound``, ``K_7``, ``t_7_s``; a :class:`MaterialFileWarning` for each impact
        whose time scale lies outside the data.
    """
    if (M is None) == (rho is None):
        raise ValueError("give exactly one of M (ball mass, kg) and rho (ball density, kg/m^3)")
    mat = read_material(path, format, nu=nu, modulus_unit=modulus_unit, per_decade=per_decade)
    if M is None:
        from .scales import sphere_mass

        M = float(sphere_mass(R, rho))
    return impacts_of(mat, M, R, U0, nu, tol)


def impacts_of(mat: MaterialData, M: float, R: float, U0, nu: float,
               tol: float = 1e-2) -> list[dict]:
    """:func:`restitution_from_file` on a material already read."""
    rows = []
    for u in np.atleast_1d(np.asarray(U0, dtype=float)).tolist():
        r: Restitution = restitution(mat.law, M, R, u, nu, tol=tol)
        w = C_OMEGA / r.t_i
        rows.append({"speed_m_s": u, "e": r.e, "K": r.K, "t_i_s": r.t_i,
                     "energy_lost_J": r.energy_lost,
                     "tan_delta": float(material_tan_delta(mat.law, w, r.t_i)),
                     "omega_i_rad_s": w, "level": r.level, "bound": r.bound,
                     "K_7": r.K_7, "t_7_s": r.t_7})
        msg = mat.time_scale_warning(r.t_i)
        if msg:
            warnings.warn(MaterialFileWarning(msg), stacklevel=2)
    return rows


# --- the shipped synthetic master curve ------------------------------------------------------

#: the shipped synthetic master curve (package data): the BR law of Eq. (10) without its
#: Newtonian part, as G'(omega), G''(omega)
SYNTHETIC_MASTER = "br_eq10_master_synthetic.csv"
#: the law behind it: the paper's BR (T, q, C = 0.87 G_e, G_e = 1.4e6/3 Pa), C T dropped
SYNTHETIC_LAW = Eq10Law(T=1.517e-3, q=0.362, C=0.87 * 1.4e6 / 3, dashpot=False)


def eq10_dynamic_moduli(law: Eq10Law, omega) -> tuple[np.ndarray, np.ndarray]:
    """G'(omega), G''(omega) (Pa) of an Eq. (10) law from its spectrum H by quadrature in
    ln lambda: G' = C + int H w^2/(1 + w^2) dln lambda, G'' = omega C T [dashpot] +
    int H w/(1 + w^2) dln lambda, w = omega lambda (independent of any Prony series)."""
    from scipy.integrate import quad

    from .spectrum import spectrum

    out_p, out_pp = [], []
    for w in np.atleast_1d(np.asarray(omega, float)):
        x0 = -math.log(w)  # ln lambda at the Debye peak

        def h(x):
            return float(spectrum(math.exp(x), law.T, law.q, law.C))

        kw = {"limit": 500, "epsabs": 0.0, "epsrel": 1e-11}
        gp = sum(quad(lambda x, x0=x0: h(x) / (1 + math.exp(2 * (x0 - x))), a, b, **kw)[0]
                 for a, b in ((x0 - 60, x0), (x0, x0 + 60)))
        gpp = sum(quad(lambda x, x0=x0: h(x) / (2 * math.cosh(x - x0)), a, b, **kw)[0]
                  for a, b in ((x0 - 60, x0), (x0, x0 + 60)))
        out_p.append(law.C + gp)
        out_pp.append(gpp + (w * law.C * law.T if law.dashpot else 0.0))
    return np.array(out_p), np.array(out_pp)


def synthetic_master_text(law: Eq10Law = SYNTHETIC_LAW, f_min: float = 1e-2,
                          f_max: float = 1e7, per_decade: int = 10) -> str:
    """The shipped synthetic master curve: pyvisco's two-row header, f (Hz), G_stor and G_loss
    (Pa, 7 significant digits) of ``law`` (:func:`eq10_dynamic_moduli`), with ``#`` lines
    saying what it is."""
    n = int(round(math.log10(f_max / f_min) * per_decade)) + 1
    f = np.array([float(f"{x:.6g}") for x in np.logspace(math.log10(f_min),
                                                           math.log10(f_max), n)])
    gp, gpp = eq10_dynamic_moduli(law, 2 * math.pi * f)
    lines = [
        "# SYNTHETIC master curve (not a measurement): the BR law of Eq. (10) of the paper, "
        f"T = {law.T:g} s, q = {law.q:g}, C = {law.C:.7g} Pa, Newtonian part C T "
        f"{'kept' if law.dashpot else 'dropped'}",
        "# as shear G'(omega), G''(omega) by quadrature of its spectrum "
        "(viscoimpact.material_files.eq10_dynamic_moduli)",
        "f,G_stor,G_loss", "Hz,Pa,Pa"]
    lines += [f"{a:.6g},{b:.7g},{c:.7g}" for a, b, c in zip(f, gp, gpp, strict=True)]
    return "\n".join(lines) + "\n"


def regenerate_synthetic_master() -> Path:
    """Rewrite the shipped synthetic master curve (package data)."""
    from .materials import shipped_data

    path = shipped_data(SYNTHETIC_MASTER)
    path.write_text(synthetic_master_text(), encoding="utf-8")
    return path
