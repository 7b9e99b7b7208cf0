"""One job, many artifacts (issue 27): the batched Vertigo chain's adapter.

A batched stage's rule (workflow/rules/vertigo.smk, modes.smk, report.smk validate) runs once for
the default and every model variant. Its single param ``batch`` lists one item per artifact the job
writes, built at parse time by common.smk (chain_batch):

    {"variant": name, "output": path, "inputs": {name: path | [paths]}, "params": {name: value},
     "wildcards": {name: value}}

``params`` is exactly what the per-variant rule of this stage received before (chain.stage_params),
``inputs`` exactly the files it read. :func:`jobs` yields, per item, a stand-in for the ``snakemake``
object with that item's input, params, output and wildcards, so a stage script's per-artifact body
is unchanged; while it is current, the sidecar written by ``_common.write_nc`` (record_hash) records
that item's params and input hashes, not the job's: each artifact keeps its own provenance record,
the parse-time check (provenance.smk, through common.smk's provenance_artifact_params) compares it
with that item alone, and an artifact whose item did not change comes out byte-identical.

An item whose artifact this very item already made (same params, input hashes, script, library
source, package versions and commit, the artifact and its sidecar untouched: :func:`unchanged`) is
not computed again: its files are kept as they are, only marked as written by this run, so a stage
job rerun for one variant's edit recomputes that variant only. The outputs are flagged update()
(Snakemake leaves them in place; a failed job restores them).

I/O only; no physics.
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
from pathlib import Path

import _common


class Named(list):
    """A list of values with attribute and key access, like Snakemake's Namedlist: iterating gives
    the values (a list value flattened, as Snakemake flattens a named input list)."""

    def __init__(self, mapping: dict | None = None, flatten: bool = False):
        mapping = dict(mapping or {})
        values = []
        for v in mapping.values():
            if flatten and isinstance(v, (list, tuple)):
                values.extend(v)
            else:
                values.append(v)
        super().__init__(values)
        self._names = mapping
        for k, v in mapping.items():
            object.__setattr__(self, k, v)

    def keys(self):
        return self._names.keys()

    def items(self):
        return self._names.items()

    def get(self, key, default=None):
        return self._names.get(key, default)

    def __getitem__(self, key):
        if isinstance(key, str):
            return self._names[key]
        return super().__getitem__(key)


class Job:
    """The ``snakemake`` object of one artifact of a batched job."""

    def __init__(self, snakemake, item: dict):
        self.rule = snakemake.rule
        self.variant = item.get("variant", "default")
        self.input = Named(item.get("inputs") or {}, flatten=True)
        self.params = Named(item.get("params") or {})
        outputs = item["output"] if isinstance(item["output"], list) else [item["output"]]
        self.output = Named({f"out{i}": p for i, p in enumerate(outputs)})
        self.wildcards = Named(item.get("wildcards") or {})
        self.log = snakemake.log
        self.scriptdir = getattr(snakemake, "scriptdir", None)
        self.threads = getattr(snakemake, "threads", 1)


@contextlib.contextmanager
def artifact_record(job: Job):
    """While current, the sidecars written record ``job``'s params and input hashes (record_hash reads
    _common.RULE): the record a per-variant job of the same rule would have written."""
    from vtolstudy.claims.staleness import params_record

    saved = {k: _common.RULE.get(k) for k in ("params", "inputs")}
    try:
        _common.RULE["params"] = params_record(dict(job.params.items()))
    except (TypeError, ValueError):
        _common.RULE["params"] = None
    _common.RULE["inputs"] = {str(p): _common.sha256_file(p) for p in job.input if _path_is_file(p)}
    try:
        yield job
    finally:
        _common.RULE.update(saved)


def _path_is_file(p) -> bool:
    import os

    return os.path.isfile(str(p))


# ---------------------------------------------------------------- reuse of an unchanged item
#: where a batched job remembers, per artifact, what made it (not an output: a cache like .snakemake/'s)
MEMO_DIR = Path(".snakemake") / "vtolstudy_batch"
_CODE: dict = {}


def code_digest() -> str:
    """sha256 over every source file that can change an artifact besides the params and inputs: the
    library (vtolstudy/**.py), the workflow scripts (workflow/scripts/*.py) and the package versions."""
    if "digest" not in _CODE:
        import vtolstudy

        h = hashlib.sha256()
        roots = [Path(vtolstudy.__file__).resolve().parent, Path(__file__).resolve().parent]
        for root in roots:
            for f in sorted(root.rglob("*.py")):
                h.update(str(f.relative_to(root)).encode())
                h.update(f.read_bytes())
        h.update(json.dumps(_common.versions(), sort_keys=True).encode())
        _CODE["digest"] = h.hexdigest()
    return _CODE["digest"]


def _item_key(job: Job) -> str:
    rec = {"rule": job.rule, "params": _common.RULE.get("params"), "inputs": _common.RULE.get("inputs"),
           "code": _common.RULE.get("code_sha256"), "source": code_digest(),
           "commit": _common.git_commit(), "outputs": list(job.output)}
    return hashlib.sha256(json.dumps(rec, sort_keys=True, default=str).encode()).hexdigest()


def _memo_path(output) -> Path:
    return MEMO_DIR / f"{output}.json"


def unchanged(job: Job) -> bool:
    """True when every output of ``job`` exists as this very item (same params, input hashes, script,
    library, package versions and commit) made it, its bytes and its sidecar untouched since: the
    item need not be computed again (its files are kept, byte-identical). The outputs are flagged
    update() (common.smk), so Snakemake leaves them in place for the job to decide."""
    key = _item_key(job)
    for out in job.output:
        out = Path(out)
        side = _common.hash_record_path(out)
        try:
            memo = json.loads(_memo_path(out).read_text())
            rec = json.loads(side.read_text())
        except (OSError, ValueError):
            return False
        if memo.get("key") != key or not out.is_file():
            return False
        sha = _common.sha256_file(out)
        if not (sha == memo.get("sha256") == rec.get("sha256")) or memo.get("sidecar") != _sha_text(side):
            return False
        if rec.get("params") != _common.RULE.get("params") or rec.get("inputs") != _common.RULE.get("inputs"):
            return False
    return True


def _sha_text(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def remember(job: Job) -> None:
    """Record what made ``job``'s outputs (for :func:`unchanged` in a later run)."""
    key = _item_key(job)
    for out in job.output:
        out = Path(out)
        side = _common.hash_record_path(out)
        if not out.is_file() or not side.is_file():
            continue
        memo = _memo_path(out)
        try:
            memo.parent.mkdir(parents=True, exist_ok=True)
            tmp = memo.with_name(f".{memo.name}.{os.getpid()}.tmp")
            tmp.write_text(json.dumps({"key": key, "sha256": _common.sha256_file(out), "sidecar": _sha_text(side)}))
            os.replace(tmp, memo)
        except OSError:   # a cache: a read-only .snakemake/ only costs a recomputation next time
            pass


def _touch(job: Job) -> None:
    """Mark the kept outputs as written by this run (Snakemake compares modification times)."""
    for out in job.output:
        for p in (Path(out), _common.hash_record_path(out)):
            os.utime(p, None)


def jobs(snakemake, log: logging.Logger | None = None):
    """Yield a :class:`Job` per item of ``snakemake.params.batch`` (in order), each inside
    :func:`artifact_record`; an item whose outputs this very item made (:func:`unchanged`) is kept as
    it is, not yielded. A job whose params have no ``batch`` is yielded as itself."""
    import time

    items = getattr(snakemake.params, "batch", None)
    if items is None:
        yield snakemake
        return
    for item in items:
        job = Job(snakemake, item)
        t0 = time.process_time()
        with artifact_record(job):
            if unchanged(job):
                _touch(job)
                state = "kept"
            else:
                yield job
                remember(job)
                state = "computed"
        if log is not None:   # benchmarks/bench_pipeline.py reads these lines (the per-variant CPU)
            log.info("BATCH_ITEM rule=%s variant=%s output=%s cpu_s=%.3f %s", snakemake.rule, job.variant,
                     job.output[0], time.process_time() - t0, state)
