"""The CSV readers: DMA master curve, relaxation curve, pyvisco's Prony series."""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..hereditary import Prony
from ._common import (
    MaterialData,
    MaterialFileWarning,
    _check_axis,
    _check_modulus,
    _check_unit,
    _col_label,
    _err,
    _kind,
    _read_table,
    _shear_note,
    _to_shear,
)
from ._fit import EXTEND_MASTER, EXTEND_RELAXATION, _tau_grid, fit_prony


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
    _check_unit(path, names, units, xname, xunit)
    kind, stor = _kind(path, names, ("stor",))
    loss = f"{kind}_loss"
    if loss not in names:
        raise _err(path, f"no column {loss} beside {stor}", line=1)
    f = _check_axis(path, names, cols, lines, xname, "frequency")
    s = _to_shear(kind, nu, path)
    Gp = _check_modulus(path, names, units, cols, lines, stor, positive=True) * s
    Gpp = _check_modulus(path, names, units, cols, lines, loss, positive=True) * s
    omega = f * factor
    t_lo, t_hi = 1.0 / omega[-1], 1.0 / omega[0]
    prony, info = fit_prony(_tau_grid(t_lo, t_hi, per_decade, EXTEND_MASTER), omega=omega,
                            G_stor=Gp, G_loss=Gpp)
    info["per_decade"] = per_decade
    return MaterialData(prony, str(path), "master", kind, nu, (t_lo, t_hi), info,
                        {"omega": omega, "G_stor": Gp, "G_loss": Gpp},
                        (f"{kind}' and {kind}'' from columns {stor}, {loss}{_shear_note(kind, nu)}",
                         f"Prony fit: NNLS on {info['grid']} relaxation times over the data's "
                         f"{t_lo:.3g}-{t_hi:.3g} s and {EXTEND_MASTER} decades beyond, "
                         f"{info['modes']} modes kept, rms relative residual "
                         f"{info['residual']:.3g}", *_merged_note(info)))


def _read_relaxation(path, nu, per_decade):
    names, units, cols, lines = _read_table(path)
    if "t" not in names:
        raise _err(path, "no time column t (s) in the names row", line=1)
    _check_unit(path, names, units, "t", "s")
    if "T" in names and "Set" in names:
        raise _err(path, "columns T and Set: raw relaxation tests, not a master curve (shift "
                   "them first)", line=1)
    kind, rel = _kind(path, names, ("relax",))
    t = _check_axis(path, names, cols, lines, "t", "time")
    G = _check_modulus(path, names, units, cols, lines, rel, positive=True)
    G = G * _to_shear(kind, nu, path)
    prony, info = fit_prony(_tau_grid(t[0], t[-1], per_decade, EXTEND_RELAXATION), t=t,
                            G_relax=G)
    info["per_decade"] = per_decade
    return MaterialData(prony, str(path), "relaxation", kind, nu, (float(t[0]), float(t[-1])),
                        info, {"t": t, "G_relax": G},
                        (f"{kind}(t) from column {rel}{_shear_note(kind, nu)}",
                         f"Prony fit: NNLS on {info['grid']} relaxation times, {info['modes']} "
                         f"modes kept, rms relative residual {info['residual']:.3g}",
                         *_merged_note(info)))


def _read_prony(path, nu):
    names, units, cols, lines = _read_table(path)
    if "tau_i" not in names:
        raise _err(path, "no column tau_i (s) in the names row", line=1)
    _check_unit(path, names, units, "tau_i", "s")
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
        v = _check_modulus(path, names, units, cols, lines, name, positive=name != ei)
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
                        (f"{tau.size} Prony terms{_shear_note(kind, nu)}",))
