# Provenance checked on every run, before any job (issue 22, item 1). Included at the end of the
# Snakefile, once every rule is defined. For each existing output of each rdef, the sidecar
# <artifact>.sha256 (what its producer recorded: params, input hashes, script hash, size) is
# compared with what the current config, inputs and code give that job
# (vtolstudy.claims.staleness.stale_reason). A mismatch prints one line naming the file and why,
# and the file is forced (as `-R FILE` would: Snakemake's DAG.forcefiles, filled while the DAG is
# built), so its rule and everything that depends on it rerun, also without `.snakemake/` (a
# copied study, a fresh CI cache) and in a dry run. Cheap: sidecars and sizes are read, data is
# not hashed (the consumers' input guard and `verify` do that).
import inspect as _pinspect
import json as _pjson
import os as _pos
import sys as _psys

#: outputs never compared: the run's own bookkeeping (verify reads everything, snapshot folders
#: record themselves)
PROVENANCE_SKIP_RULES = ("all", "verify", "snapshot")
#: roots walked once for existing outputs
PROVENANCE_ROOTS = ("results", "report")
_PROV = {"stale": None, "printed": False}
#: the reasons reach every job (report_html lists them); "[]" until the check finds a stale artifact
_pos.environ.setdefault("VTOLSTUDY_RERUN_REASONS", "[]")


envvars:
    "VTOLSTUDY_RERUN_REASONS",


def _prov_files():
    out = set()
    for root in PROVENANCE_ROOTS:
        for d, dirs, files in _pos.walk(root) if _pos.path.isdir(root) else ():
            dirs[:] = sorted(x for x in dirs if x != "history")  # snapshot folders: not outputs of a job
            for f in files:
                if not f.endswith((".sha256", ".tmp")) and not f.startswith("."):
                    out.add(_pos.path.join(d, f).replace(_pos.sep, "/"))
    return out


def _prov_sidecar(path, cache):
    if path not in cache:
        try:
            with open(f"{path}.sha256", encoding="utf-8") as f:
                cache[path] = _pjson.load(f)
        except (OSError, ValueError):
            cache[path] = None
    return cache[path]


def _prov_file_sha(path, cache):
    key = ("sha", path)
    if key not in cache:
        import hashlib

        try:
            if _pos.path.getsize(path) > 2_000_000:
                cache[key] = None  # a large non-artifact input: Snakemake's mtime check only
            else:
                with open(path, "rb") as f:
                    cache[key] = hashlib.sha256(f.read()).hexdigest()
        except OSError:
            cache[key] = None
    return cache[key]


def _prov_params(rdef, wildcards):
    """{name: value} of the rule's params for these wildcards; the callables that need more than
    the wildcards (input, output, threads) are left out (not compared)."""
    from snakemake.iocontainers import Wildcards

    w = Wildcards(fromdict=wildcards)
    out = {}
    for name, value in rdef.params._allitems():
        if name is None:
            continue
        if callable(value):
            try:
                n = len(_pinspect.signature(value).parameters)
            except (TypeError, ValueError):
                continue
            if n != 1:
                continue
            value = value(w)
        out[name] = value
    return out


def _prov_config_key(params):
    """config_key(name, path) for describe_change: the dotted config key a params leaf comes from,
    found as the config node equal to the param's value (None: named params.<name>...)."""
    from vtolstudy.claims.staleness import canonical

    def find(name, rest):
        target = canonical(params.get(name))
        stack = [((), config)]
        while stack:
            path, node = stack.pop()
            if path and canonical(node) == target:
                return ".".join(map(str, (*path, *rest)))
            if isinstance(node, dict):
                stack.extend(((*path, k), v) for k, v in sorted(node.items(), reverse=True))
        return None

    return find


def provenance_stale(resources=None):
    """{artifact path: one-line reason} for every existing output whose provenance does not match."""
    if _PROV["stale"] is not None:
        return _PROV["stale"]
    from vtolstudy.claims.staleness import stale_reason

    data = {r["path"]: r["sha256"] for r in (resources or DATA_RESOURCES)}
    files = _prov_files()
    cache, stale = {}, {}
    producers = {}
    from snakemake.io import is_flagged

    for rdef in workflow.rules:
        if rdef.name in PROVENANCE_SKIP_RULES or not rdef.script:
            continue
        for pattern in rdef.output:
            if is_flagged(pattern, "directory"):
                continue
            if not pattern.get_wildcard_names():
                if str(pattern) in files:
                    producers.setdefault(str(pattern), []).append((rdef, {}))
                continue
            for f in sorted(files):
                m = pattern.match(f)
                if m:
                    producers.setdefault(f, []).append((rdef, m.groupdict()))
    for f, cands in sorted(producers.items()):
        rec = _prov_sidecar(f, cache)
        if len(cands) > 1:  # two rules' patterns match: the one its sidecar names, else not compared
            cands = [c for c in cands if isinstance(rec, dict) and c[0].name == rec.get("rule")]
            if len(cands) != 1:
                continue
        rdef, wc = cands[0]
        try:
            params = _prov_params(rdef, wc)
            # a batched job (issue 27, common.smk): the params of the item that writes f
            params = provenance_artifact_params(rdef.name, f, params)
        except Exception:  # noqa: BLE001 - an output the current config does not ask for (a removed variant)
            continue
        inputs = {}
        for p in sorted((rec or {}).get("inputs") or {}) if isinstance(rec, dict) else ():
            if p in data:
                inputs[p] = data[p]
            elif _pos.path.isfile(f"{p}.sha256"):
                side = _prov_sidecar(p, cache)
                inputs[p] = side.get("sha256") if isinstance(side, dict) else None
            elif _pos.path.isfile(p):
                inputs[p] = _prov_file_sha(p, cache)
        script = _pos.path.normpath(_pos.path.join(_pos.path.dirname(rdef.snakefile), rdef.script))
        code = _prov_file_sha(script, cache) if _pos.path.isfile(script) else None
        reason = stale_reason(
            f,
            rec,
            size=_pos.path.getsize(f),
            producer=rdef.name,
            params=params,
            input_hashes=inputs,
            code_sha256=code,
            config_key=_prov_config_key(params),
        )
        if reason:
            stale[f] = (rdef.name, reason)
    _PROV["stale"] = stale
    return stale


def provenance_hook(wildcards=None):
    """Input function of check_data and all (no input): while the DAG is built, force every stale
    artifact (DAG.forcefiles, what `-R FILE` fills) and print why, once."""
    run_guard()
    stale = provenance_stale()
    dag = getattr(workflow, "dag", None)
    if stale and dag is not None:
        dag.forcefiles.update(stale)
    if stale and not _PROV["printed"]:
        _PROV["printed"] = True
        lines = [f"{reason}: rerunning {rdef} and what depends on it" for f, (rdef, reason) in sorted(stale.items())]
        for line in lines:
            _psys.stderr.write(f"PROVENANCE: {line}\n")
        _pos.environ["VTOLSTUDY_RERUN_REASONS"] = _pjson.dumps(lines)  # the report lists them (report.py)
    return []


# ---- issue 22, item 5: a concurrent run named as such; temp files of killed jobs cleaned
RUN_PID_FILE = ".snakemake/vtolstudy_run.pid"


def _pid_alive(pid):
    try:
        _pos.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _other_run():
    """The pid of another live run of this folder (its pid file), else None."""
    try:
        pid = int(open(RUN_PID_FILE).read().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    return pid if pid != _pos.getpid() and _pid_alive(pid) else None


def _claim_run():
    """Write our pid (removed at exit); a stale file of a killed run is replaced."""
    import atexit

    _pos.makedirs(_pos.path.dirname(RUN_PID_FILE), exist_ok=True)
    with open(RUN_PID_FILE, "w") as f:
        f.write(f"{_pos.getpid()}\n")

    def release():
        try:
            if int(open(RUN_PID_FILE).read().split()[0]) == _pos.getpid():
                _pos.remove(RUN_PID_FILE)
        except (OSError, ValueError, IndexError):
            pass

    atexit.register(release)


def _clean_temp_files():
    """Remove the temporary files (.<name>.<random>.tmp) that killed jobs left under results/ and
    report/ (atomic writes: a finished job never leaves one). Only when no other run is active."""
    import shutil

    n, size = 0, 0
    for root in PROVENANCE_ROOTS:
        for d, dirs, files in _pos.walk(root) if _pos.path.isdir(root) else ():
            for name in [*files, *dirs]:
                if name.startswith(".") and name.endswith(".tmp"):
                    p = _pos.path.join(d, name)
                    try:
                        if _pos.path.isdir(p):
                            size += sum(
                                _pos.path.getsize(_pos.path.join(a, b)) for a, _, bs in _pos.walk(p) for b in bs
                            )
                            shutil.rmtree(p)
                        else:
                            size += _pos.path.getsize(p)
                            _pos.remove(p)
                        n += 1
                    except OSError:
                        pass
            dirs[:] = [x for x in dirs if not (x.startswith(".") and x.endswith(".tmp"))]
    if n:
        _psys.stderr.write(f"CLEANED: removed {n} temporary file(s) ({size / 1e6:.1f} MB) left by interrupted jobs\n")


def run_guard():
    """Once, while the DAG is built (before Snakemake's check of incomplete files): stop with one
    line if another run is active in this folder; else claim the folder and clean temp files."""
    if _PROV.get("guarded") or not workflow.is_main_process:
        return
    _PROV["guarded"] = True
    other = _other_run()
    dry = bool(getattr(workflow, "dryrun", False))
    if other is not None:
        msg = (
            f"another run of this study (pid {other}) is active in this folder; wait for it to finish "
            f"(its jobs are not 'incomplete': do not use --rerun-incomplete or --unlock while it runs)"
        )
        if dry:
            _psys.stderr.write(f"WARNING: {msg}\n")
            return
        stop(msg)
    if not dry:
        _claim_run()
        _clean_temp_files()
