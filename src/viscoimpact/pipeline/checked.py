"""The measurement files checked at parse time, with a cache of the files that passed (by
SHA-256 and checking code), and the scatter widths of the approx7 rules."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from .datafiles import _load_schema, data_file, data_path, schema_dir
from .errors import ConfigError


def measurement_defaults(basedir: str | Path) -> dict:
    """The defaults of the optional keys of a measurements entry, from its schema (validate
    does not fill them in through the $ref)."""
    props = _load_schema(schema_dir(basedir), "measurements.schema.yaml")["items"]["properties"]
    return {k: v["default"] for k, v in props.items() if "default" in v}


#: files that passed the measurement checks, by SHA-256, so that an unchanged file is not
#: parsed again at every start (relative to the working directory)
CHECKED_CACHE = Path(".snakemake") / "viscoimpact" / "measurements_checked.json"


def _checker_stamp() -> str:
    """What the cache of checked files depends on: the checking code and its limits."""
    import hashlib

    from .. import __version__, checks, files, universal
    from ..measurements import entries, identify, read

    h = hashlib.sha256(__version__.encode())
    for mod in (read, entries, identify, universal, checks, files):
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()


def _load_checked(path: Path, stamp: str) -> dict[str, list[str]]:
    import json

    try:
        if path.stat().st_size > 2**20:
            return {}
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict) or data.get("stamp") != stamp:
        return {}
    good = data.get("good")
    ok = isinstance(good, dict) and all(
        isinstance(v, list) and all(isinstance(m, str) for m in v) for v in good.values())
    return dict(good) if ok else {}


def _save_checked(path: Path, stamp: str, good: dict[str, list[str]]) -> None:
    import json

    from ..io import write_text

    try:
        # keep the cache small: the most recent files only
        items = list(good.items())[-256:]
        write_text(json.dumps({"stamp": stamp, "good": dict(items)}), path)
    except OSError:  # a read-only working directory: no cache, nothing else changes
        pass


def checked_measurements(cfg: Mapping, basedir: str | Path,
                         cache: str | Path | None = CHECKED_CACHE) -> dict[str, dict]:
    """name -> config entry (schema defaults filled in), after checking every file at parse
    time: a malformed file stops the run before any job, naming file, line and column.

    A file that passed before (same SHA-256 of its bytes, same checking code) is not parsed
    again: the file ``cache`` (None: no cache) records them, so that ``snakemake -n`` does not
    pay for parsing a large measurement file at every start."""
    entries = cfg.get("measurements") or []
    if not entries:
        return {}
    defaults = measurement_defaults(basedir)
    entries = [{**defaults, **e} for e in entries]
    for i, e in enumerate(entries):  # a viscoimpact:NAME out of the data folder, by its key
        try:
            data_file(basedir, e.get("file", ""))
        except ConfigError as err:
            raise ConfigError(f"invalid config: measurements[{i}].file: {err}") from None
    from ..measurements.entries import check_entries
    from ..measurements.read import MeasurementsError

    stamp = _checker_stamp() if cache is not None else ""
    good = _load_checked(Path(cache), stamp) if cache is not None else None
    before = dict(good) if good is not None else None
    try:
        checked = check_entries(entries, known_good=good,
                                resolve=lambda f: Path(data_file(basedir, f)))
    except MeasurementsError as err:
        raise ConfigError(f"invalid config: {err}") from None
    if cache is not None and good != before:
        _save_checked(Path(cache), stamp, good)
    return {e["name"]: e for e in checked}


def approx7_sizes(cfg: Mapping, basedir: str | Path) -> tuple[int, int]:
    """Number of BR diameters and of one-mode G_1 values: the scatter widths of approx7."""
    from ..materials import load_materials
    from ..replication.approx7 import br_grid, one_mode_grid

    materials = load_materials(data_path(cfg, basedir, "materials", "data_file"))
    diameters, _ = br_grid(cfg["hereditary"], materials)
    g1, _ = one_mode_grid(cfg["hereditary"])
    return diameters.size, g1.size
