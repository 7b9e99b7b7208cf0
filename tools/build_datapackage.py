"""Regenerate data/datapackage.json from data/sources.yaml.

For every listed file: its sha256 and byte size, and for tabular files a
Table Schema inferred by frictionless (then checked by the check_data rule).
Run from the repository root after adding or deliberately changing a data
file: ``python tools/build_datapackage.py``. Commit both files.
"""
import hashlib
import json
from pathlib import Path

import yaml
from frictionless import describe

DATA = Path("data")


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def name_of(path: str) -> str:
    return path.replace("/", "-").replace(".", "-").replace("_", "-").lower()


def main():
    spec = yaml.safe_load((DATA / "sources.yaml").read_text())
    resources = []
    for entry in sorted(spec["resources"], key=lambda e: e["path"]):
        path = DATA / entry["path"]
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
            described = describe(str(path), type="resource")
            res.update({"profile": "tabular-data-resource", "format": "csv", "encoding": "utf-8",
                        "schema": described.schema.to_dict()})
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
