"""The card readers: an Abaqus *VISCOELASTIC, TIME=PRONY block with its *ELASTIC, and a law
YAML (Eq. 10 or constants)."""

from __future__ import annotations

import math
import re
import warnings

import numpy as np

from ..hereditary import Prony
from ..ladder import Eq10Law
from ._common import (
    DASHPOT_LAMBDA,
    MODULUS_UNITS,
    MaterialData,
    MaterialFileError,
    MaterialFileWarning,
    _err,
    _plausible,
    read_text,
)

_KEYWORD = re.compile(r"^\s*\*(?!\*)\s*([A-Za-z][A-Za-z ]*?)\s*(?:,(.*))?$")


def _abaqus_blocks(text: str) -> list:
    """The keyword blocks of an Abaqus input: [KEYWORD, {OPTION: VALUE}, line, [(line,
    data line), ...]] each, comments and empty lines skipped."""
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
    return blocks


def _numbers(path, n: int, line: str, k: int, what: str) -> list[float]:
    """The first ``k`` comma-separated numbers of data line ``n``, naming line and column."""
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


def _prony_rows(path, vrows: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(g_i, k_i, tau_i) of the *VISCOELASTIC data lines, each checked."""
    g, k, tau = [], [], []
    for n, line in vrows:
        gi, ki, ti = _numbers(path, n, line, 3, "*VISCOELASTIC (g_i, k_i, tau_i)")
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
    return np.array(g), np.array(k), np.array(tau)


def _read_abaqus(path, nu, modulus_unit):
    text = read_text(path)
    if modulus_unit not in MODULUS_UNITS:
        raise MaterialFileError(f"modulus_unit {modulus_unit!r} not understood; one of "
                                f"{', '.join(MODULUS_UNITS)}")
    blocks = _abaqus_blocks(text)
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
    if not erows:
        raise _err(path, "*ELASTIC has no data line (E, nu)", line=eline)
    n, line = erows[0]
    E, nu_file = _numbers(path, n, line, 2, "*ELASTIC (E, nu)")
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
    g, k, tau = _prony_rows(path, vrows)
    if not g.size:
        raise _err(path, "*VISCOELASTIC has no data line (g_i, k_i, tau_i)", line=vline)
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
        node = yaml.compose(read_text(path))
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
        note = f"Eq. (10): T = {law.T:g} s, q = {law.q:g}, C = {law.C:g} Pa"
    else:
        G, eta, lam = vals["G_Pa"], vals["eta_Pa_s"], DASHPOT_LAMBDA
        law = Prony(G, [eta / lam] if eta > 0 else [0.0], [lam])
        note = (f"constant G_i = {G:g} Pa, eta_i = {eta:g} Pa s (the dashpot as one mode at "
                f"lambda = {lam:g} s)")
    return MaterialData(law, str(path), "law", "G", nu, None, None, {}, (note,))
