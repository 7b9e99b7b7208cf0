"""check_data: verify every resource of data/datapackage.json (sha256 and Table Schema)."""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    pkg_path = Path(snakemake.input.package)
    base = pkg_path.parent
    pkg = json.loads(pkg_path.read_text())
    report, errors = [], []
    for res in pkg["resources"]:
        path = base / res["path"]
        if not path.is_file():
            errors.append(f"data file {path} listed in {pkg_path} is missing")
            continue
        expected = res["hash"].split(":", 1)[1]
        actual = _common.sha256_file(path)
        entry = {"name": res["name"], "path": str(path), "expected_sha256": expected, "actual_sha256": actual,
                 "hash_ok": expected == actual}
        if expected != actual:
            errors.append(f"data file {path} changed: expected sha256 {expected}, got {actual} "
                          f"(if the change is deliberate, run tools/build_datapackage.py and commit)")
        if "schema" in res:
            from frictionless import Resource
            report_ = Resource(res, basepath=str(base)).validate()
            entry["schema_ok"] = bool(report_.valid)
            if not report_.valid:
                errs = report_.flatten(["rowNumber", "fieldName", "type", "note"])[:5]
                errors.append(f"data file {path} does not match its Table Schema: {errs}")
        report.append(entry)
        log.info("%s: sha256 %s schema %s", path, "ok" if entry["hash_ok"] else "CHANGED", entry.get("schema_ok", "n/a"))
    if errors:
        for e in errors:
            log.error(e)
        _common.fail("; ".join(errors))
    _common.write_text(snakemake.output[0], json.dumps({"package": str(pkg_path), "resources": report}, indent=2) + "\n")


main(snakemake)  # noqa: F821
