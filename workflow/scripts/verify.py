"""verify: re-hash every artifact against the sha256 its producing rule recorded (<artifact>.sha256)."""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    problems, ok = [], 0
    for f in snakemake.params.files:
        path, side = Path(f), _common.hash_record_path(f)
        if not path.is_file():
            problems.append(f"{f} is missing (rebuild: snakemake --cores 2)")
            continue
        if not side.is_file():   # every producer records one (issue 22): a missing sidecar is a fault
            problems.append(f"{f} has no {side.name} (its provenance record was deleted or never written; "
                            f"rebuild: snakemake --cores 2 -R {f})")
            continue
        try:
            rec = json.loads(side.read_text(encoding="utf-8"))
            if not isinstance(rec, dict):
                raise ValueError("not a JSON object")
        except (OSError, UnicodeDecodeError, ValueError) as e:   # a garbage sidecar: named, no traceback
            problems.append(f"{side} cannot be read ({type(e).__name__}: {' '.join(str(e).split())[:80]}); "
                            f"rebuild: snakemake --cores 2 -R {f}")
            continue
        actual = _common.sha256_file(path)
        if actual != rec.get("sha256"):
            problems.append(f"{f} changed since rule {rec.get('rule')} wrote it (sha256 {actual[:12]}... != "
                            f"recorded {str(rec.get('sha256'))[:12]}...; rebuild: snakemake --cores 2 -R {rec.get('rule')})")
            continue
        ok += 1
    for p in problems:
        log.error(p)
    # the answer of `verify` is its output: on the terminal too (a job's INFO lines go to its log only)
    msg = f"verify: {ok} of {len(snakemake.params.files)} artifacts match the hash their producer recorded"
    log.info(msg)
    print(msg, file=sys.stderr)
    if problems:
        _common.fail(f"verify: {len(problems)} artifact(s) fail: " + "; ".join(problems))


main(snakemake)  # noqa: F821
