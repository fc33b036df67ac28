"""Data-file settings: which keys name a file, how a path resolves (``viscoimpact:NAME``
confined to the package's data folder), and the guarded check of each file before any job."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import yaml

from ..files import SHIPPED, GuardedFileError, file_kind, shipped_path
from .deps import package_dir
from .errors import ConfigError


def schema_dir(basedir: str | Path) -> Path:
    """The JSON Schemas of the config (``<basedir>/workflow/schemas``)."""
    return Path(basedir).resolve() / "workflow" / "schemas"


def _load_schema(schemas: Path, name: str) -> dict:
    return yaml.safe_load((schemas / name).read_text())


def data_file_keys(schemas: Path, schema: dict | None = None, key: tuple = (),
                   root: dict | None = None) -> Iterator[tuple]:
    """Keys (tuples) that a schema marks ``x-data-file: true``: a path to a file that must
    exist, resolved as :func:`data_file`."""
    if schema is None:
        schema = _load_schema(schemas, "config.schema.yaml")
    ref = schema.get("$ref")
    if ref and ref.startswith("#/"):  # a definition inside the same schema file
        schema = root
        for part in ref[2:].split("/"):
            schema = schema[part]
    elif ref:
        schema = root = _load_schema(schemas, ref)
    if schema.get("x-data-file"):
        yield key
    for name, sub in schema.get("properties", {}).items():
        yield from data_file_keys(schemas, sub, key + (name,),
                                  root if root is not None else schema)


#: prefix of a data-file setting that names a file shipped with the package, in
#: ``viscoimpact/data/`` beside the Snakefile (``viscoimpact:materials.yaml``):
#: :data:`viscoimpact.files.SHIPPED`


def shipped_data_dir(basedir: str | Path) -> Path:
    """The data files shipped with the workflow's package sources (``<basedir>/src/viscoimpact/
    data``): what a ``viscoimpact:NAME`` setting names."""
    return package_dir(basedir) / "data"


def data_file(basedir: str | Path, path: str | Path) -> str:
    """A path setting resolved by the one rule of docs/paths.md: ``viscoimpact:NAME`` is the
    shipped data file NAME (:func:`shipped_data_dir`; a NAME leaving that folder, such as
    ``../../etc/passwd``, is refused with ConfigError before anything is read), an absolute
    path is itself, and a relative path is relative to the working directory
    (``--directory``, where ``results/`` goes), returned unchanged since Snakemake reads it
    there too."""
    s = str(path)
    if s.startswith(SHIPPED):
        try:
            return str(shipped_path(shipped_data_dir(basedir), s.removeprefix(SHIPPED)))
        except GuardedFileError as err:
            raise ConfigError(str(err)) from None
    return s


def missing_data_file(basedir: str | Path, key: str, path: str | Path) -> str | None:
    """None if the path setting ``key`` names an existing regular file, else a message naming
    the key, the value, what the path is (missing, a FIFO, a device, a directory, a kernel
    pseudo-file), the base it was looked up in (and a likely fix)."""
    try:
        full = Path(data_file(basedir, path))
    except ConfigError as err:
        return f"{key}: {err}"
    kind = file_kind(full)
    if kind is None:
        return None
    s = str(path)
    if kind != "no such file":
        return f"{key}: data file {s!r}: {kind}"
    if s.startswith(SHIPPED):
        names = sorted(str(p.relative_to(shipped_data_dir(basedir)))
                       for p in shipped_data_dir(basedir).rglob("*") if p.is_file())
        return (f"{key}: data file {s!r} not found: no {s.removeprefix(SHIPPED)!r} among the "
                f"shipped data files in {shipped_data_dir(basedir)} ({', '.join(names)})")
    if full.is_absolute():
        return f"{key}: data file {s!r} not found"
    msg = (f"{key}: data file {s!r} not found: relative paths are relative to the working "
           f"directory {Path.cwd()} (docs/paths.md); looked for {full.resolve()}")
    shipped = shipped_data_dir(basedir) / Path(s).name
    if shipped.is_file():
        msg += f"; the shipped file of that name is {SHIPPED}{Path(s).name}"
    elif (Path(basedir) / s).is_file():
        msg += (f"; {Path(basedir).resolve() / s} exists beside the Snakefile: give it as an "
                "absolute path")
    return msg


def data_path(cfg: Mapping, basedir: str | Path, section: str, key: str) -> str:
    """The data file ``cfg[section][key]``, resolved as :func:`data_file`."""
    return data_file(basedir, cfg[section][key])


def check_data_files(cfg: Mapping, basedir: str | Path) -> None:
    """Every data-file setting (see :func:`data_file_keys`) names an existing regular file."""
    for key in data_file_keys(schema_dir(basedir)):
        node: Any = cfg
        for k in key:
            node = node.get(k) if isinstance(node, dict) else None
        if node is None:
            continue  # an optional setting left out
        msg = missing_data_file(basedir, ".".join(key), node)
        if msg is not None:
            raise ConfigError(f"invalid config: {msg}")
