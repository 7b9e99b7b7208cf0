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

Issue 31 added two fields, backward compatible (a record without them is compared as before):
``modules`` ({project module path: sha256 of its bytes} of every project module the job had imported
when it recorded: vtolstudy/, workflow/scripts/ helpers, report/) and ``mtime_ns`` (the artifact's
mtime when recorded). :func:`changed_modules` names the modules whose bytes differ now; the parse-time
check reruns exactly the jobs that imported one. An artifact's content is compared with its recorded
sha256 (``content_sha256`` of :func:`stale_reason`) whenever its size or mtime differ from the record,
and always for artifacts of a few MB or less (the Snakefile decides; hashing costs ~3 ms per MB).
An input's current hash is read from its own sidecar or from data/datapackage.json.

A comment-only edit of a module: its bytes change, so its digest changes; :func:`code_digest` (the
module's AST, which has no comments and no layout) tells a comment or formatting edit from a change of
the program. The parse-time check keeps the digests of the module versions it has seen
(.snakemake/), so an edit of comments alone is recognised and does not rerun; without that memory
(a copied study without .snakemake/) it reruns, erring on the side of recomputing.

Pure functions: dicts and strings in, a one-line reason (or None) out.
"""
from __future__ import annotations

import ast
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
                   inputs: Mapping[str, str] | None, code_sha256: str | None, *,
                   modules: Mapping[str, str] | None = None, mtime_ns: int | None = None) -> dict:
    """The provenance record a producer writes beside its artifact (JSON-able). ``modules``:
    {project module path: sha256 of its bytes} of the modules the job imported (issue 31);
    ``mtime_ns``: the artifact's mtime when recorded (the parse-time check re-hashes a file whose
    size or mtime moved)."""
    rec = {"version": RECORD_VERSION, "file": str(file), "sha256": sha256, "bytes": int(nbytes), "rule": rule,
           "params": params_record(params or {}), "inputs": dict(sorted((inputs or {}).items())),
           "code_sha256": code_sha256}
    if modules is not None:
        rec["modules"] = dict(sorted(modules.items()))
    if mtime_ns is not None:
        rec["mtime_ns"] = int(mtime_ns)
    return rec


def code_digest(source: bytes | str) -> str | None:
    """sha256 of a Python module's abstract syntax tree (no comments, no layout, no line numbers;
    docstrings kept: they are string constants of the program). None when it does not parse."""
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError):
        return None
    return hashlib.sha256(ast.dump(tree, annotate_fields=False).encode("utf-8")).hexdigest()


def changed_modules(record: Mapping | None, current: Mapping[str, str | None],
                    same_program=None) -> list[str]:
    """The project modules the job that wrote ``record`` imported whose bytes differ now, sorted.

    ``current``: {module path: its sha256 now, or None when the file is gone}, for (at least) the
    modules the record names. ``same_program(path, old_sha256, new_sha256)`` may say that two
    versions differ in comments or layout only (:func:`code_digest` equal): such a module is not
    counted. A record without ``modules`` (older producers) names none."""
    mods = record.get("modules") if isinstance(record, Mapping) else None
    if not isinstance(mods, Mapping):
        return []
    out = []
    for m, old in sorted(mods.items()):
        new = current.get(m)
        if new == old:
            continue
        if new is not None and same_program is not None and same_program(m, old, new):
            continue
        out.append(m)
    return out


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
                 input_hashes: Mapping[str, str | None], code_sha256: str | None, config_key=None,
                 content_sha256: str | None = None) -> str | None:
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
    content_sha256 : the artifact's sha256 now, or None when not computed (a large file whose size
        and mtime are those recorded).
    """
    if not isinstance(record, Mapping) or record.get("version") != RECORD_VERSION:
        return f"{path} has no provenance record of this version ({path}.sha256 missing, unreadable or older)"
    if record.get("file") != path:
        return f"{path} was made as {record.get('file')} (copied in from elsewhere)"
    if record.get("rule") not in (producer, None):
        return f"{path} was made by rule {record.get('rule')}, not {producer}"
    if record.get("bytes") != size:
        return f"{path} has {size:,} bytes, its producer wrote {record.get('bytes'):,} (truncated or replaced)"
    if content_sha256 is not None and content_sha256 != record.get("sha256"):
        return (f"{path} changed since rule {record.get('rule')} wrote it (sha256 {content_sha256[:12]}..., "
                f"recorded {str(record.get('sha256'))[:12]}...; same size: replaced or edited)")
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
