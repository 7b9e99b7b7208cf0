"""Regenerate data/datapackage.json from data/sources.yaml.

For every listed file: its sha256 and byte size, and for tabular files a
Table Schema inferred by frictionless (then checked by the check_data rule).
Run from the repository root after adding or deliberately changing a data
file: ``python tools/build_datapackage.py``. Commit both files.
"""
import sys
import csv
import hashlib
import json
from pathlib import Path

import yaml
from frictionless import Dialect, describe

DATA = Path("data")


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def name_of(path: str) -> str:
    return path.replace("/", "-").replace(".", "-").replace("_", "-").lower()


def multirow_names(path: Path, n_rows: int) -> list[str]:
    """Column names of a file whose header spans ``n_rows`` rows.

    Each row's labels are carried right over blank cells (a label spans the
    columns up to the next one: ``AR = 0.5,,AR = 0.75`` over ``X,Y,X``), then the
    rows are joined with a space: ``AR = 0.5 X``, ``AR = 0.5 Y``, ...
    """
    with path.open(newline="", encoding="utf-8") as f:
        rows = [row for _, row in zip(range(n_rows), csv.reader(f))]
    width = max(len(r) for r in rows)
    filled = []
    for row in rows:
        row, last = row + [""] * (width - len(row)), ""
        filled.append([last := (c.strip() or last) for c in row])
    return [" ".join(p for p in parts if p) for parts in zip(*filled)]


def main():
    spec = yaml.safe_load((DATA / "sources.yaml").read_text())
    resources = []
    for entry in sorted(spec["resources"], key=lambda e: e["path"]):
        path = DATA / entry["path"]
        if not path.is_file():
            sys.exit(f"ERROR: data/sources.yaml lists {path.relative_to(DATA.parent)}, which is missing: restore it "
                     f"with git, or drop its entry from data/sources.yaml, then rerun python tools/build_datapackage.py")
        res = {
            "name": name_of(entry["path"]),
            "path": entry["path"],
            "title": entry["title"],
            "description": entry.get("description", ""),
            "sources": entry["sources"],
            "hash": "sha256:" + sha256(path),
            "bytes": path.stat().st_size,
        }
        if entry.get("tabular", False):
            n_header = int(entry.get("header_rows", 1))
            # a multi-row header is not one a Table Schema can name (blank and repeated labels):
            # the dialect skips those rows and the schema names the columns from them
            dialect = {"header": False, "commentRows": list(range(1, n_header + 1))} if n_header > 1 else None
            described = describe(str(path), type="resource",
                                 **({"dialect": Dialect.from_descriptor(dialect)} if dialect else {}))
            schema = described.schema.to_dict()
            if dialect:
                for field, label in zip(schema["fields"], multirow_names(path, n_header)):
                    field["name"] = field["title"] = label
            res.update({"profile": "tabular-data-resource", "format": "csv", "encoding": "utf-8",
                        **({"dialect": dialect} if dialect else {}), "schema": schema})
        else:
            res["format"] = path.suffix.lstrip(".")
        resources.append(res)
    pkg = {
        "name": "vtolstudy-data",
        "title": "Inputs of the vtolstudy reproduction",
        "description": "Every input of the pipeline with its sha256 and provenance. Regenerate with tools/build_datapackage.py.",
        "licenses": [{"name": "other", "title": "see each resource's sources"}],
        "resources": resources,
    }
    (DATA / "datapackage.json").write_text(json.dumps(pkg, indent=2, sort_keys=False) + "\n")
    print(f"wrote data/datapackage.json with {len(resources)} resources")


if __name__ == "__main__":
    main()
