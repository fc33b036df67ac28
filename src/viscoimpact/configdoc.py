"""config/README.md, written from the workflow's config schema and its default config.

The schema (workflow/schemas/*.schema.yaml) is the one home of what each key means and which
values it takes; config/config.yaml of its default.  :func:`config_readme` lays both out as
one table per section, so the README cannot drift from either
(tests/unit/test_conventions.py compares it with the file).  Regenerate with
``python -m viscoimpact.configdoc > config/README.md``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import yaml

_HEAD = """\
# Configuration of the workflow

`config/config.yaml` holds the pipeline's scientific settings (grids, tolerances, data files);
`workflow/schemas/config.schema.yaml` (one schema file per section beside it) says what each key
takes, and the Snakefile checks a config against it before any job runs, naming the key of a bad
value.  Override a key with `snakemake --config fig2='{validity_tolerance: 0.05}'`, or give a
file of your own with `--configfile my.yaml` (its values override the default's, key by key).  Write
floats with a decimal point (`1.0e-4`, not `1e-4`: YAML 1.1 reads `1e-4` as a string).  Data
files: `viscoimpact:NAME` is a file shipped with the package, any other relative path is
relative to the working directory (docs/paths.md).  A rule's params hold only the keys it reads,
so changing a key reruns just the rules that read it.

This file is generated from the schema and the defaults (`python -m viscoimpact.configdoc >
config/README.md`); edit those, not this.
"""


def _load(path: Path) -> Any:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def _resolve(node: Any, here: Path, root: dict) -> Any:
    """``node`` with a ``$ref`` (to a file beside ``here`` or to ``#/$defs/...``) replaced."""
    while isinstance(node, dict) and "$ref" in node:
        ref = node["$ref"]
        if ref.startswith("#/"):
            target: Any = root
            for part in ref[2:].split("/"):
                target = target[part]
            node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
        else:
            node = _load(here.parent / ref)
    return node


def _text(s: Any) -> str:
    return " ".join(str(s).split()).replace("|", "\\|")


def _default(value: Any) -> str:
    if value is None:
        return ""
    return "`" + json.dumps(value, ensure_ascii=False).replace("|", "\\|") + "`"


def _rows(schema: dict, here: Path, root: dict, prefix: str, default: Any) -> list[str]:
    rows = []
    for key, sub in (schema.get("properties") or {}).items():
        sub = _resolve(sub, here, root)
        name = f"{prefix}.{key}"
        value = default.get(key) if isinstance(default, dict) else None
        if sub.get("type") == "object" and "properties" in sub:
            if sub.get("description"):
                rows.append(f"| `{name}` | | {_text(sub['description'])} |")
            rows += _rows(sub, here, root, name, value)
        else:
            shown = value if value is not None else sub.get("default")
            rows.append(f"| `{name}` | {_default(shown)} | {_text(sub.get('description', ''))} |")
    return rows


def config_readme(schema_path: str | Path, config_path: str | Path) -> str:
    """The text of config/README.md: for each section of the schema at ``schema_path``, its
    description and a table of its keys (dotted), their defaults (from ``config_path``) and
    meanings."""
    schema_path, config_path = Path(schema_path), Path(config_path)
    top = _load(schema_path)
    config = _load(config_path) or {}
    out = [_HEAD]
    for section, ref in top["properties"].items():
        sub_path = schema_path.parent / ref["$ref"]
        sub = _load(sub_path)
        out += [f"## `{section}`", "", _text(sub.get("description", "")), ""]
        if sub.get("type") == "array":
            item = _resolve(sub["items"], sub_path, sub)
            out += [f"A list of entries (default `{json.dumps(config.get(section))}`), each with:",
                    ""]
            rows = _rows(item, sub_path, sub, f"{section}[]", None)
        else:
            rows = _rows(sub, sub_path, sub, section, config.get(section))
        out += ["| key | default | meaning |", "|---|---|---|", *rows, ""]
    return "\n".join(out)


if __name__ == "__main__":  # pragma: no cover - python -m viscoimpact.configdoc [ROOT]
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
    sys.stdout.write(config_readme(root / "workflow/schemas/config.schema.yaml",
                                   root / "config/config.yaml"))
