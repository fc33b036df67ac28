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

from ..loss_tangent import C_OMEGA
from ._common import (
    DASHPOT_LAMBDA,
    FORMATS,
    MODULUS_UNITS,
    PER_DECADE,
    PLAUSIBLE_PA,
    MaterialData,
    MaterialFileError,
    MaterialFileWarning,
)
from ._fit import EXTEND_MASTER, EXTEND_RELAXATION, fit_prony
from ._impacts import (
    SYNTHETIC_LAW,
    SYNTHETIC_MASTER,
    eq10_dynamic_moduli,
    impacts_of,
    material_tan_delta,
    regenerate_synthetic_master,
    restitution_from_file,
    synthetic_master_text,
)
from ._read import detect_format, read_material

__all__ = ["C_OMEGA", "DASHPOT_LAMBDA", "EXTEND_MASTER", "EXTEND_RELAXATION", "FORMATS",
           "MODULUS_UNITS", "PER_DECADE", "PLAUSIBLE_PA", "SYNTHETIC_LAW", "SYNTHETIC_MASTER",
           "MaterialData", "MaterialFileError", "MaterialFileWarning", "detect_format",
           "eq10_dynamic_moduli", "fit_prony", "impacts_of", "material_tan_delta",
           "read_material", "regenerate_synthetic_master", "restitution_from_file",
           "synthetic_master_text"]
