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

I/O only; no physics.
"""
from __future__ import annotations

import contextlib
import logging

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


def jobs(snakemake, log: logging.Logger | None = None):
    """Yield a :class:`Job` per item of ``snakemake.params.batch`` (in order), each inside
    :func:`artifact_record`. A job whose params have no ``batch`` is yielded as itself."""
    items = getattr(snakemake.params, "batch", None)
    if items is None:
        yield snakemake
        return
    import time

    for item in items:
        job = Job(snakemake, item)
        t0 = time.process_time()
        with artifact_record(job):
            yield job
        if log is not None:   # benchmarks/bench_pipeline.py reads these lines (the per-variant CPU)
            log.info("BATCH_ITEM rule=%s variant=%s output=%s cpu_s=%.3f", snakemake.rule, job.variant,
                     job.output[0], time.process_time() - t0)
