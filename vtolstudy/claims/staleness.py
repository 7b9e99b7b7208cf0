"""Is an existing artifact what the current config, inputs and code would make? (issue 22, item 1)

Snakemake decides what to rerun from its own metadata (``.snakemake/``) and from mtimes. A copy
of a built study without ``.snakemake/``, a rolled-back artifact with its old sidecar, an input
edited with its mtime restored: in each the artifact records a different origin than the one the
run would give, and nothing compared them. Every producer now writes, in the artifact's sidecar
``<artifact>.sha256`` (workflow/scripts/_common.record_hash), a :func:`sidecar_record`: the
artifact's sha256 and size, the rule, the job's params (the only way config reaches code), the
sha256 of each input it read and of its stage's script. At parse time the Snakefile
(workflow/rules/provenance.smk) gives :func:`stale_reason` the sidecar and what the current
config would give; a reason marks the artifact for rerun, with everything that depends on it.

Cheap by design: the artifact's size, never its data, is compared (the data is hashed by every
consumer's input guard and by ``verify``); an input's current hash is read from its own sidecar
or from data/datapackage.json, never recomputed.

Pure functions: dicts and strings in, a one-line reason (or None) out.
"""
from __future__ import annotations

import hashlib
import json
from typing import Any, Mapping

#: the form of the record; a sidecar of another form (older producers) counts as missing
RECORD_VERSION = 2
_MISSING = object()


def canonical(value: Any) -> Any:
    """A params value in its JSON form (tuples as lists, keys as strings, other objects as str),
    so that the producer's record and the parse-time value compare equal when they are equal."""
    return json.loads(json.dumps(value, sort_keys=True, default=str))


def params_record(params: Mapping[str, Any]) -> dict:
    """{param name: canonical value} of a job's params (Snakemake's ``params`` as a mapping)."""
    return {str(k): canonical(v) for k, v in sorted(params.items())}


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def sidecar_record(file: str, sha256: str, nbytes: int, rule: str, params: Mapping | None,
                   inputs: Mapping[str, str] | None, code_sha256: str | None) -> dict:
    """The provenance record a producer writes beside its artifact (JSON-able)."""
    return {"version": RECORD_VERSION, "file": str(file), "sha256": sha256, "bytes": int(nbytes), "rule": rule,
            "params": params_record(params or {}), "inputs": dict(sorted((inputs or {}).items())),
            "code_sha256": code_sha256}


def _leaf_diff(old: Any, new: Any, path: tuple = ()) -> tuple[tuple, Any, Any] | None:
    """The first (sorted) place where two JSON values differ: (path, old, new)."""
    if isinstance(old, dict) and isinstance(new, dict):
        for k in sorted(set(old) | set(new)):
            a, b = old.get(k, _MISSING), new.get(k, _MISSING)
            if a != b:
                return _leaf_diff(a, b, (*path, k))
        return None
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new)):
            if a != b:
                return _leaf_diff(a, b, (*path, i))
        return None
    return None if old == new else (path, old, new)


def _show(v: Any) -> str:
    if v is _MISSING:
        return "(absent)"
    text = json.dumps(v, sort_keys=True) if not isinstance(v, str) else v
    return text if len(text) <= 60 else text[:57] + "..."


def describe_change(recorded: Mapping, current: Mapping, config_key=None) -> str | None:
    """'vertigo.trim.V_step = 0.2; the config says 0.5' for the first differing params leaf, or None.

    ``config_key(param_name, path_in_param)`` may name the config key a params leaf comes from
    (the Snakefile finds it in the config); by default the leaf is named ``params.<name>.<path>``.
    """
    d = _leaf_diff(dict(recorded), dict(current))
    if d is None:
        return None
    path, old, new = d
    name, rest = str(path[0]), tuple(path[1:])
    key = (config_key(name, rest) if config_key else None) or ".".join(["params", name, *map(str, rest)])
    return f"{key} = {_show(old)}; the config says {_show(new)}"


def stale_reason(path: str, record: Mapping | None, *, size: int, producer: str, params: Mapping | None,
                 input_hashes: Mapping[str, str | None], code_sha256: str | None, config_key=None) -> str | None:
    """Why the existing artifact ``path`` is not what the current run would make, in one line; or None.

    Parameters
    ----------
    record : the artifact's sidecar (:func:`sidecar_record`), or None when absent or unreadable.
    size : the artifact's size now (bytes).
    producer : the rule that makes ``path`` in the current DAG (not named ``rule``: a Snakemake keyword).
    params : the params the current config gives that job (only those that could be evaluated at
        parse time: the others are not compared), or None to skip the comparison.
    input_hashes : {input path: its current sha256 (from its sidecar or the data package), or None
        when unknown} for the inputs the record names.
    code_sha256 : the sha256 of the stage's script now, or None when unknown.
    """
    if not isinstance(record, Mapping) or record.get("version") != RECORD_VERSION:
        return f"{path} has no provenance record of this version ({path}.sha256 missing, unreadable or older)"
    if record.get("file") != path:
        return f"{path} was made as {record.get('file')} (copied in from elsewhere)"
    if record.get("rule") not in (producer, None):
        return f"{path} was made by rule {record.get('rule')}, not {producer}"
    if record.get("bytes") != size:
        return f"{path} has {size:,} bytes, its producer wrote {record.get('bytes'):,} (truncated or replaced)"
    if params is not None:
        # every param evaluated now is compared (one the producer did not have is a change, as for
        # Snakemake's own params trigger); a recorded one that could not be evaluated now is not
        rec = record.get("params") or {}
        now = params_record(params)
        change = describe_change({k: rec[k] for k in now if k in rec}, now, config_key)
        if change:
            return f"{path} was made with {change}"
    for p, h in sorted((record.get("inputs") or {}).items()):
        cur = input_hashes.get(p)
        if cur is not None and cur != h:
            return f"{path} was made from another {p} (sha256 {h[:12]}..., now {cur[:12]}...)"
    if code_sha256 is not None and record.get("code_sha256") not in (None, code_sha256):
        return f"{path} was made by another version of its script (rule {producer})"
    return None
