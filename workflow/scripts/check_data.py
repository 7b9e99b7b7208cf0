"""check_data: validate data/datapackage.json with frictionless (sha256, byte size, dialect, Table Schema).

The checks are frictionless's own (``Package.validate``: the same as
``frictionless validate data/datapackage.json``): a resource whose bytes differ from its
recorded ``hash`` gives a ``hash-count`` error, which is reported as "changed: expected
sha256 A, got B"; any other error (schema, dialect, byte count) is reported with its row,
field and note (a changed size is the same change as the hash). Writes results/data_check.json: one entry per resource with the expected
and the actual sha256 (the consumers re-check their inputs against it).
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    from frictionless import Package

    pkg_path = Path(snakemake.input.package)
    base = pkg_path.parent
    pkg = json.loads(pkg_path.read_text())
    missing = [base / r["path"] for r in pkg["resources"] if not (base / r["path"]).is_file()]
    if missing:  # frictionless would say "scheme-error"; name the file and the package instead
        _common.fail("; ".join(f"data file {p} listed in {pkg_path} is missing" for p in missing))
    report = Package(str(pkg_path)).validate()
    by_name = {t.name: t for t in report.tasks}
    entries, errors = [], []
    for res in pkg["resources"]:
        path = base / res["path"]
        task = by_name[res["name"]]
        expected = res["hash"].split(":", 1)[1]
        actual = task.stats.get("sha256") or _common.sha256_file(path)
        other = [e for e in task.errors if e.type not in ("hash-count", "byte-count")]
        entry = {"name": res["name"], "path": str(path), "expected_sha256": expected, "actual_sha256": actual,
                 "hash_ok": expected == actual, "schema_ok": not other if "schema" in res else "n/a"}
        if expected != actual:
            errors.append(f"data file {path} changed: expected sha256 {expected}, got {actual} "
                          f"(if the change is deliberate, run tools/build_datapackage.py and commit)")
        if other:
            errs = [[getattr(e, "row_number", None), getattr(e, "field_name", None), e.type, e.note]
                    for e in other[:5]]
            errors.append(f"data file {path} does not match its resource description (dialect, Table Schema, "
                          f"bytes): {errs}")
        entries.append(entry)
        log.info("%s: sha256 %s, schema %s", path, "ok" if entry["hash_ok"] else "CHANGED", entry["schema_ok"])
    for e in report.errors:  # package-level errors (descriptor)
        errors.append(f"{pkg_path}: {' '.join(e.message.split())}")
    if errors:
        for e in errors:
            log.error(e)
        _common.fail("; ".join(errors))
    _common.write_text(snakemake.output[0],
                       json.dumps({"package": str(pkg_path), "validator": "frictionless Package.validate",
                                   "resources": entries}, indent=2) + "\n")


main(snakemake)  # noqa: F821
