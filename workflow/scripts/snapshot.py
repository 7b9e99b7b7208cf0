"""snapshot: record this run in results/history/ (vtolstudy.claims.history; files via report.history).

Inputs (named): validation, data_check, artifacts (netCDF), variants (the model variants' artifacts
and validation tables, issue 10), code.  Params: config (the resolved
config, exactly as the rules saw it), commit (resolved when the workflow was parsed), history
(the folder).  Output: results/history/latest.json = {"latest": id, "previous": id | null,
"ids": [...]}.  A new snapshot folder <sequence>_<config sha12> is written only when the config
sha256, the validation table or an artifact's sha256 differs from the newest snapshot's.
"""
import json
import os
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root: the report/ package
import _common  # noqa: E402

from report import history as RH  # noqa: E402
from vtolstudy.claims import history as H  # noqa: E402
from vtolstudy.claims.provenance import config_hash  # noqa: E402


def _dump(obj) -> str:
    return json.dumps(obj, sort_keys=True, indent=1, default=str) + "\n"


def main(snakemake):
    log = _common.setup_log(snakemake)
    p = snakemake.params
    config = json.loads(json.dumps(dict(p.config), default=str))   # plain JSON values, as hashed
    folder = Path(p.history)
    out = Path(snakemake.output[0])
    for note in RH.heal(folder, out):     # damaged folders and pointer set aside, stray temp folders removed
        log.warning("history: %s", note)
    validation = RH.read_validation(snakemake.input.validation)
    files = [snakemake.input.validation, snakemake.input.data_check, *snakemake.input.artifacts,
             *getattr(snakemake.input, "variants", []), *getattr(snakemake.input, "uq", []),
             *getattr(snakemake.input, "sections", [])]   # the optional sections' artifacts (beyond the paper)
    artifacts = RH.artifact_records(sorted(set(map(str, files))))
    cfg_sha = config_hash(config)
    val_sha = H.validation_digest(validation)

    ids = RH.history_ids(folder)
    prev = RH.read_meta(folder / ids[-1]) if ids else None
    prev_artifacts = json.loads((folder / ids[-1] / "artifacts.json").read_text()) if ids else None
    if prev is not None:
        prev = {**prev, "artifacts": prev_artifacts}
    if H.needs_snapshot(prev, cfg_sha, val_sha, artifacts):
        seq = H.next_sequence(ids)
        sid = H.snapshot_id(seq, cfg_sha)
        rules = H.rules_rerun(prev_artifacts, artifacts)
        meta = {"id": sid, "sequence": seq, "previous": ids[-1] if ids else None, "commit": str(p.commit),
                "config_sha256": cfg_sha, "validation_sha256": val_sha,
                "rules_rerun": rules["rule"].tolist()}
        tmp = folder / f".{sid}.{os.getpid()}.tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        try:
            tmp.mkdir(parents=True)
            (tmp / "config.json").write_text(_dump(config))
            (tmp / "summary.json").write_text(_dump(H.summaries(validation)))
            (tmp / "artifacts.json").write_text(_dump(artifacts))
            (tmp / RH.OUTPUTS).write_text(_dump(RH.output_records(artifacts)))   # every stage's outputs
            shutil.copyfile(snakemake.input.validation, tmp / "validation.csv")
            (tmp / "meta.json").write_text(_dump(meta))    # last: a folder without meta.json is ignored
            tmp.rename(folder / sid)
        except OSError as e:    # a full disk: no half-written folder left, the snapshots before kept
            shutil.rmtree(tmp, ignore_errors=True)
            _common.disk_fault(folder / sid, e)
        ids.append(sid)
        log.info("new snapshot %s (previous %s); rules rerun: %s", sid, meta["previous"],
                 ", ".join(meta["rules_rerun"]) or "none")
    else:
        log.info("config and results equal snapshot %s: no new snapshot", ids[-1])
    pointer = {"latest": ids[-1], "previous": ids[-2] if len(ids) > 1 else None, "ids": ids}
    _common.write_text(out, _dump(pointer))   # atomic; rebuilt from the folders on every run


main(snakemake)  # noqa: F821
