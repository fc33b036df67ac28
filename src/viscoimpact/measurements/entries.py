"""The config's measurement entries checked before any job: names, paths, each file read and
(for the restitution-only fit) its identifiability planned, with a cache of files that passed.

Apart from :mod:`.read` because it needs :mod:`.identify`, which builds on :mod:`.read`.
"""

from __future__ import annotations

import hashlib
import json
import re
import warnings
from collections.abc import Callable, Mapping, MutableMapping, Sequence
from pathlib import Path

from . import read
from .full import entry_model
from .identify import entry_modulus, plan, uses_identify
from .read import (
    NAME_PATTERN,
    STANDARD_GRAVITY,
    MeasurementsError,
    MeasurementsWarning,
    excerpt,
    read_bytes,
)

#: in the cache of checked files: the entry goes through the restitution-only fit
_RESTITUTION_MARK = "#inversion=restitution"


def check_entries(entries: Sequence[Mapping], key: str = "measurements",
                  known_good: MutableMapping[str, list[str]] | None = None,
                  resolve: Callable[[str], Path] = Path) -> list[dict]:
    """Check the config's measurement entries beyond the schema: each name a safe identifier
    and unique, its ``model`` and ``model_tolerance`` valid (:func:`.full.check_model`), each
    file path free of braces (Snakemake would expand ``{name}`` in it), each
    file present, regular and well-formed (:func:`read_impacts`).  Raises
    :class:`MeasurementsError` naming the config key; returns the entries as dicts.

    ``resolve`` maps a ``file`` setting to the path read (the workflow's: ``viscoimpact:NAME``
    is a shipped file, docs/paths.md).
    ``known_good`` maps the SHA-256 of files that passed before to the warnings they gave: such
    a file is not parsed again (its warnings are repeated), and files that pass are added.
    """
    names: dict[str, int] = {}
    out = []
    for i, e in enumerate(entries):
        where = f"{key}[{i}]"
        name = e.get("name")
        if not (isinstance(name, str) and re.fullmatch(NAME_PATTERN, name)):
            raise MeasurementsError(f"{where}.name: must match {NAME_PATTERN} (letters, digits, "
                                    f"_); got {excerpt(str(name))}")
        if name in names:
            raise MeasurementsError(
                f"{where}.name: {name!r} is already the name of {key}[{names[name]}]")
        names[name] = i
        entry_model(e, f"{where} ({name}): ")  # model, model_tolerance: before any file
        path = _entry_path(e, where, resolve)
        try:
            restitution = _check_file(path, e, known_good)
        except MeasurementsError as err:
            raise MeasurementsError(f"{where} ({name}): {err}") from None
        # the restitution-only fit has no bootstrap (its covariance gives the errors), nor
        # the Prony inversion (its band is a bootstrap of the linearised fit)
        prony = e.get("law") == "prony"
        out.append({**e, "inversion": "prony" if prony else
                    "restitution" if restitution else "times",
                    **({"bootstrap_resamples": 0} if restitution or prony else {})})
    return out


def _entry_path(e: Mapping, where: str, resolve: Callable[[str], Path]) -> Path:
    """The file of an entry: no braces in its setting, present (MeasurementsError naming
    ``where``)."""
    file = str(e["file"])
    if "{" in file or "}" in file:
        raise MeasurementsError(
            f"{where}.file: braces are not allowed in a file path (Snakemake reads "
            f"{{...}} as a wildcard); rename the file; got {excerpt(file, 80)}")
    path = resolve(file)
    if not path.exists() and not path.is_symlink():
        base = ("" if path.is_absolute() else
                f"; relative paths are relative to the working directory {Path.cwd()}")
        raise MeasurementsError(f"{where}.file: no such file: {file} (looked for "
                                f"{path.resolve()}{base})")
    return path


def _check_file(path: Path, e: Mapping, known_good: MutableMapping[str, list[str]] | None
                ) -> bool:
    """Read and check the file of entry ``e`` (or find it in ``known_good``, repeating its
    warnings); whether it goes through the restitution-only fit."""
    g = e.get("gravity_m_s2", STANDARD_GRAVITY)
    data = read_bytes(path)
    # what the check depends on beyond the bytes: the entry's settings of the fit
    settings = {k: e.get(k) for k in ("gravity_m_s2", "law", "modulus_Pa",
                                      "modulus_kind", "poisson_ratio")}
    digest = hashlib.sha256(data).hexdigest() + "|" + json.dumps(settings, sort_keys=True)
    if known_good is not None and digest in known_good:
        cached = known_good[digest]
        for msg in cached:
            if msg != _RESTITUTION_MARK:
                warnings.warn(msg, MeasurementsWarning, stacklevel=3)
        return _RESTITUTION_MARK in cached
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MeasurementsWarning)
        imp = read.parse_impacts(path, data, g)
    restitution = uses_identify(imp, e) and e.get("law") != "prony"
    if e.get("law") == "prony":
        _check_prony(imp, e)
    elif restitution:
        plan(imp, e.get("law", "spectrum"), entry_modulus(e))
    msgs = [str(w.message) for w in caught if w.category is MeasurementsWarning]
    for w in caught:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if known_good is not None:
        known_good[digest] = msgs + ([_RESTITUTION_MARK] if restitution else [])
    return restitution


def _check_prony(imp, e: Mapping) -> None:
    """law prony: contact times on every row (or modulus_Pa as G_inf) and enough impacts
    over enough durations for a spectrum (:func:`.prony_fit.check_data`), before any job."""
    from .prony_fit import SpectrumInversionError, check_data

    if not imp.all_times:
        if entry_modulus(e) is None:
            raise MeasurementsError(
                f"law prony: {int((~imp.has_time).sum())} of {imp.n} rows have no contact "
                "time; give every contact time, or modulus_Pa (the equilibrium modulus "
                "G_inf): K alone does not fix the time scale of a spectrum")
        return
    try:
        check_data(imp.contact_time_s, imp.n)
    except SpectrumInversionError as err:
        raise MeasurementsError(str(err)) from None
