# Provenance checked on every run, before any job (issue 22, item 1; issue 31, items 1-2). Included
# at the end of the Snakefile, once every rule is defined. For each existing output of each rdef,
# the sidecar <artifact>.sha256 (what its producer recorded: params, input hashes, script hash, the
# hashes of every project module the job imported, size, mtime, sha256) is compared with what the
# current config, inputs, code and bytes give that job (vtolstudy.claims.staleness). A mismatch
# prints one line naming the file (or, for code, the module) and why, and the file is forced (as
# `-R FILE` would: Snakemake's DAG.forcefiles, filled while the DAG is built), so its rule and
# everything that depends on it rerun, also without `.snakemake/` (a copied study, a fresh CI
# cache) and in a dry run. The artifact's bytes are hashed whenever its size or mtime differ from
# the record, and always below PROVENANCE_HASH_ALWAYS_BYTES (all of results/ but the gathered
# propagation: ~3 ms per MB); each module file is hashed once per run.
import inspect as _pinspect
import json as _pjson
import os as _pos
import sys as _psys
from pathlib import PurePath as _Path

#: outputs never compared: the run's own bookkeeping (verify reads everything, snapshot folders
#: record themselves)
PROVENANCE_SKIP_RULES = ("all", "verify")
#: outputs compared for their bytes only (size and sha256 against the record), not params or code:
#: the history pointer (its folders record themselves; a damaged pointer is rebuilt: case C18)
PROVENANCE_CONTENT_ONLY = ("snapshot",)
#: roots walked once for existing outputs
PROVENANCE_ROOTS = ("results", "report")
_PROV = {"stale": None, "printed": False}
#: artifacts up to this size are re-hashed on every run; larger ones when size or mtime moved
PROVENANCE_HASH_ALWAYS_BYTES = 4_000_000
#: the digests (code_digest: the AST, no comments) of the module versions the jobs imported, one
#: file per sha256 of their bytes (_common.remember_digest): a comment-only edit reruns nothing
CODE_DIGESTS = ".snakemake/vtolstudy_code"
#: the reasons reach every job (report_html lists them); "[]" until the check finds a stale artifact
_pos.environ.setdefault("VTOLSTUDY_RERUN_REASONS", "[]")


envvars:
    "VTOLSTUDY_RERUN_REASONS",


def _prov_files():
    out = set()
    for root in PROVENANCE_ROOTS:
        for d, dirs, files in _pos.walk(root) if _pos.path.isdir(root) else ():
            # snapshot folders are not outputs of a job; the history pointer beside them is (case C18)
            if _pos.path.basename(d) == "history":
                dirs[:] = []
            else:
                dirs.sort()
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


def _prov_special(root_files):
    """Stop (one line) on a file under results/ or report/ that is not a regular file (a FIFO, a
    socket, a device): reading it would block the DAG build forever (issue 31, case N43)."""
    import stat

    for p in root_files:
        try:
            mode = _pos.stat(p).st_mode
        except OSError:
            continue
        if not (stat.S_ISREG(mode) or stat.S_ISDIR(mode)):
            kind = "a FIFO (named pipe)" if stat.S_ISFIFO(mode) else "not a regular file"
            stop(
                f"{p} is {kind}, not a file the pipeline wrote; reading it would block: remove it "
                f"(rm {p}) and rerun"
            )


def _prov_artifact_sha(path, rec, cache):
    """The artifact's sha256 now: computed when its size or mtime differ from the record, or when
    it is small; None for a large file whose size and mtime are those recorded."""
    key = ("art", path)
    if key not in cache:
        st = _pos.stat(path)
        same = isinstance(rec, dict) and rec.get("bytes") == st.st_size and rec.get("mtime_ns") == st.st_mtime_ns
        if st.st_size > PROVENANCE_HASH_ALWAYS_BYTES and same:
            cache[key] = None
        else:
            cache[key] = _prov_hash_bytes(path)
    return cache[key]


def _prov_hash_bytes(path):
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


_MODS = {}


def _prov_module_sha(key):
    """sha256 of a project module's bytes now (once per run), None when the file is gone."""
    if key not in _MODS:
        try:
            _MODS[key] = _prov_hash_bytes(key) if _pos.path.isfile(key) else None
        except OSError:
            _MODS[key] = None
    return _MODS[key]


def _prov_digest_of(sha, path=None):
    """The code_digest of a module version: the one its job stored (.snakemake/vtolstudy_code/<sha>,
    _common.remember_digest), else, for the current file, parsed now."""
    if ("digest", sha) not in _PROV:
        d = None
        try:
            with open(_pos.path.join(CODE_DIGESTS, sha), encoding="utf-8") as f:
                d = f.read().strip() or None
        except OSError:
            if path is not None and _pos.path.isfile(path):
                from vtolstudy.claims.staleness import code_digest

                with open(path, "rb") as f:
                    d = code_digest(f.read())
        _PROV[("digest", sha)] = d
    return _PROV[("digest", sha)]


def _prov_same_program(key, old, new):
    """True when two versions of a module differ only in comments or layout (their ASTs are equal);
    False when the old version's digest was never stored (a copy without .snakemake/)."""
    a, b = _prov_digest_of(old), _prov_digest_of(new, key)
    return a is not None and a == b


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
    import time as _ptime

    t0 = _ptime.perf_counter()
    from vtolstudy.claims.staleness import stale_reason

    from vtolstudy.claims.staleness import changed_modules

    data = {r["path"]: r["sha256"] for r in (resources or DATA_RESOURCES)}
    files = _prov_files()
    _prov_special([*files, *(f"{f}.sha256" for f in files)])
    cache, stale = {}, {}
    code_stale = {}  # file -> (rule, [modules])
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
        if rdef.name in PROVENANCE_CONTENT_ONLY:
            reason = stale_reason(
                f,
                rec,
                size=_pos.path.getsize(f),
                producer=rdef.name,
                params=None,
                input_hashes={},
                code_sha256=None,
                content_sha256=_prov_artifact_sha(f, rec, cache),
            )
            if reason:
                stale[f] = (rdef.name, reason)
            continue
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
        script_key = _Path(_pos.path.relpath(script)).as_posix()
        if isinstance(rec, dict) and script_key in (rec.get("modules") or {}):
            code = None  # the script is one of the job's modules: compared below, a comment-only edit tolerated
        reason = stale_reason(
            f,
            rec,
            size=_pos.path.getsize(f),
            producer=rdef.name,
            params=params,
            input_hashes=inputs,
            code_sha256=code,
            config_key=_prov_config_key(params),
            content_sha256=_prov_artifact_sha(f, rec, cache),
        )
        if reason:
            stale[f] = (rdef.name, reason)
        elif isinstance(rec, dict) and isinstance(rec.get("modules"), dict):
            mods = rec["modules"]
            now = {m: _prov_module_sha(m) for m in mods}
            changed = changed_modules(rec, now, _prov_same_program)
            if changed:
                code_stale[f] = (rdef.name, changed)
    # one line per changed module (the jobs that imported it rerun, and what depends on them)
    seen = {m for _, (_, ms) in code_stale.items() for m in ms}
    by_module = {}
    for f, (r, ms) in code_stale.items():
        by_module.setdefault(ms[0], []).append((f, r))
    for m, items in sorted(by_module.items()):
        rules = sorted({r for _, r in items})
        line = (
            f"{m} changed since {len(items)} artifact(s) were made with it (rule{'s' if len(rules) > 1 else ''} "
            f"{', '.join(rules)})"
        )
        for f, r in items:
            stale[f] = (r, line)
    _PROV["stale"] = stale
    _PROV["code_modules"] = sorted(seen)
    if _pos.environ.get("VTOLSTUDY_PROVENANCE_TIMING"):  # benchmarks/: the check's own cost
        _psys.stderr.write(
            f"PROVENANCE-TIMING: {len(producers)} artifacts, {len(_MODS)} modules, "
            f"{sum(1 for k, v in cache.items() if k[0] == 'art' and v is not None)} hashed: "
            f"{_ptime.perf_counter() - t0:.3f} s\n"
        )
    return stale


#: where an artifact whose bytes no longer match its record is kept before it is rebuilt (Snakemake
#: removes a job's outputs before it runs: the damaged file would be gone without a trace)
DAMAGED_DIR = ".snakemake/vtolstudy_damaged"


def _keep_damaged(stale):
    kept = []
    for f, (rule, reason) in sorted(stale.items()):
        if "changed since rule" not in reason and "its producer wrote" not in reason:
            continue
        try:
            dst = _pos.path.join(DAMAGED_DIR, f"{f}.{_prov_hash_bytes(f)[:12]}")
            _pos.makedirs(_pos.path.dirname(dst), exist_ok=True)
            if not _pos.path.exists(dst):
                try:
                    _pos.link(f, dst)
                except OSError:
                    import shutil

                    shutil.copy2(f, dst)
            kept.append(dst)
        except OSError:
            continue
    if kept:
        _psys.stderr.write(
            f"PROVENANCE: {len(kept)} damaged or replaced file(s) kept as they were before the rebuild: "
            f"{', '.join(kept[:3])}{' ...' if len(kept) > 3 else ''}\n"
        )


def provenance_hook(wildcards=None):
    """Input function of check_data and all (no input): while the DAG is built, force every stale
    artifact (DAG.forcefiles, what `-R FILE` fills) and print why, once."""
    run_guard()
    stale = provenance_stale()
    dag = getattr(workflow, "dag", None)
    if stale and dag is not None:
        dag.forcefiles.update(stale)
        if not getattr(workflow, "dryrun", False) and workflow.is_main_process and not _PROV.get("kept"):
            _PROV["kept"] = True
            _keep_damaged(stale)
    if stale and not _PROV["printed"]:
        _PROV["printed"] = True
        lines = []
        for f, (rdef, reason) in sorted(stale.items()):
            line = (
                f"{reason}: rerunning them and what depends on them"
                if " artifact(s) were made with it " in reason
                else f"{reason}: rerunning {rdef} and what depends on it"
            )
            if line not in lines:
                lines.append(line)
        for line in lines:
            _psys.stderr.write(f"PROVENANCE: {line}\n")
        _pos.environ["VTOLSTUDY_RERUN_REASONS"] = _pjson.dumps(lines)  # the report lists them (report.py)
    return []


# ---- issue 22, item 5: a concurrent run named as such; temp files of killed jobs cleaned
RUN_PID_FILE = ".snakemake/vtolstudy_run.pid"
_PROC = _pos.path.join(_pos.sep, "proc")  # Linux's process table (start time, command line of a pid)


def _pid_alive(pid):
    try:
        _pos.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    except (OverflowError, ValueError):
        return False
    return True


def _pid_start(pid):
    """The process's start time (clock ticks since boot, /proc/<pid>/stat field 22), None if unknown."""
    try:
        with open(_pos.path.join(_PROC, str(pid), "stat"), encoding="utf-8") as f:
            return f.read().rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError):
        return None


def _pid_is_snakemake(pid):
    """Whether the process runs snakemake (True when it cannot be told: no /proc)."""
    try:
        with open(_pos.path.join(_PROC, str(pid), "cmdline"), "rb") as f:
            return b"snakemake" in f.read()
    except FileNotFoundError:
        return not _pos.path.isdir(_pos.path.join(_PROC, "self"))
    except OSError:
        return True


def _other_run():
    """The pid of another live run of this folder (its pid file), else None. The file records the
    pid and its start time: a pid reused by an unrelated process (after kill -9 or a reboot) has
    another start time, and a file of the older form is trusted only if the process runs snakemake."""
    try:
        fields = open(RUN_PID_FILE).read().split()
        pid = int(fields[0])
    except (OSError, ValueError, IndexError):
        return None
    if pid == _pos.getpid() or not _pid_alive(pid):
        return None
    start = fields[1] if len(fields) > 1 else None
    now = _pid_start(pid)
    if start is not None and now is not None:
        return pid if start == now else None
    return pid if _pid_is_snakemake(pid) else None


def _claim_run():
    """Write our pid and start time (removed at exit); a stale file of a killed run is replaced."""
    import atexit

    _pos.makedirs(_pos.path.dirname(RUN_PID_FILE), exist_ok=True)
    me = _pos.getpid()
    with open(RUN_PID_FILE, "w") as f:
        f.write(f"{me} {_pid_start(me) or ''}".rstrip() + "\n")

    def release():
        try:
            if int(open(RUN_PID_FILE).read().split()[0]) == _pos.getpid():
                _pos.remove(RUN_PID_FILE)
        except (OSError, ValueError, IndexError):
            pass

    atexit.register(release)


#: the temporary names the pipeline's writers use: .<output name>.<mkstemp's random part or a pid>.tmp
#: (workflow/scripts/_common.py atomic_path, record_hash; report/build.py), and the snapshot's
#: folder results/history/.<NNNN>_<12 hex>.<pid>.tmp (workflow/scripts/snapshot.py)
_TMP_NAME = r"^\.(?P<name>.+)\.[A-Za-z0-9_]+\.tmp$"
_SNAPSHOT_TMP = r"^\.[0-9]{4}_[0-9a-f]{12}\.[0-9]+\.tmp$"


def _declared_output(path):
    """Whether ``path`` is (the sidecar of) an output some rule of this workflow declares."""
    from snakemake.io import is_flagged

    if "outputs" not in _PROV:
        fixed, patterns = set(), []
        for rdef in workflow.rules:
            for pattern in rdef.output:
                if is_flagged(pattern, "directory"):
                    continue
                if pattern.get_wildcard_names():
                    patterns.append(pattern)
                else:
                    fixed.add(str(pattern))
        _PROV["outputs"] = (fixed, patterns)
    fixed, patterns = _PROV["outputs"]
    for p in (path, path[: -len(".sha256")] if path.endswith(".sha256") else None):
        if p is not None and (p in fixed or any(pat.match(p) for pat in patterns)):
            return True
    return False


def _pipeline_temp(folder, name):
    """Whether ``folder/name`` is a temporary file one of the pipeline's writers left (a killed
    job): its name is the writer's temp name of a declared output (never a user's own .tmp file)."""
    import re

    folder = folder.replace(_pos.sep, "/")
    if folder == "results/history" and re.match(_SNAPSHOT_TMP, name):
        return True
    m = re.match(_TMP_NAME, name)
    return bool(m) and _declared_output(f"{folder}/{m.group('name')}")


def _clean_temp_files():
    """Remove the temporary files that killed jobs left under results/ and report/ (atomic writes:
    a finished job never leaves one): only names the pipeline's writers make for a declared output
    (_pipeline_temp), so a user's own `.notes.tmp` stays. Only when no other run is active."""
    import shutil

    n, size = 0, 0
    for root in PROVENANCE_ROOTS:
        for d, dirs, files in _pos.walk(root) if _pos.path.isdir(root) else ():
            for name in [*files, *dirs]:
                if name.startswith(".") and name.endswith(".tmp"):
                    p = _pos.path.join(d, name)
                    if not _pipeline_temp(d, name):
                        continue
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
            dirs[:] = sorted(x for x in dirs if not (x.startswith(".") and x.endswith(".tmp")))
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
            f"another run of this study (pid {other}, recorded in {RUN_PID_FILE}) is active in this folder; "
            f"wait for it to finish (its jobs are not 'incomplete': do not use --rerun-incomplete or --unlock "
            f"while it runs; if no run is active, delete {RUN_PID_FILE})"
        )
        if dry:
            _psys.stderr.write(f"WARNING: {msg}\n")
            return
        stop(msg)
    if not dry:
        _claim_run()
        _clean_temp_files()


# ---- issue 31, item 6: every file the pipeline writes is a target (a deleted one is rebuilt)
def bookkeeping_targets():
    """The outputs that are only inputs of the report (the history pointer, the figure manifests,
    the print rendering) and their sidecars: targets of `rule all` and covered by `verify`, so that
    deleting one rebuilds it (Snakemake keeps a job whose intermediate input is merely missing)."""
    out = []
    names = {r.name for r in workflow.rules}
    if "snapshot" in names:
        out.append(HISTORY_POINTER)
    if "report_figures" in names:
        out += [f"results/report/figures_{v}.json" for v in report_vehicles()]
    if "report_html" in names:
        out.append("results/report/print.html")
    return [x for f in out for x in (f, f"{f}.sha256")]


# ---- issue 31, item 6: a failed rerun keeps the last good outputs
# Snakemake removes a job's existing outputs before the job starts; when the job then fails, the
# last good artifact or report is gone (case N50). At the start of a real run every existing output
# of the jobs about to run is hard-linked (no copy, no extra space until it is replaced) into
# RUN_BACKUP; when the run fails, each of those files that is now missing is put back from there
# (the old file with its old sidecar: the parse-time check reruns it next time, since its record
# does not match the current config, code or inputs), and one line says so. A successful run
# removes the backup at exit.
RUN_BACKUP = ".snakemake/vtolstudy_last_good"
_PREV_ONSTART = workflow._onstart


def _backup_outputs():
    import shutil

    shutil.rmtree(RUN_BACKUP, ignore_errors=True)
    n = 0
    dag = getattr(workflow, "dag", None)
    for job in dag.needrun_jobs() if dag is not None else ():
        for f in job.output:
            f = str(f)
            if not _pos.path.isfile(f) or _pos.path.isabs(f) or f.startswith(".."):
                continue
            dst = _pos.path.join(RUN_BACKUP, f)
            try:
                _pos.makedirs(_pos.path.dirname(dst), exist_ok=True)
                try:
                    _pos.link(f, dst)
                except OSError:  # another file system (results/ a symlink): a copy
                    shutil.copy2(f, dst)
                n += 1
            except OSError:
                continue
    _PROV["backup_n"] = n
    import atexit

    atexit.register(_drop_backup)


def _drop_backup():
    if not _PROV.get("failed"):
        import shutil

        shutil.rmtree(RUN_BACKUP, ignore_errors=True)


def _restore_outputs():
    """Put back every backed-up output that the failed run removed; one line naming them."""
    _PROV["failed"] = True
    restored = []
    for d, _, files in _pos.walk(RUN_BACKUP) if _pos.path.isdir(RUN_BACKUP) else ():
        for name in sorted(files):
            src = _pos.path.join(d, name)
            f = _pos.path.relpath(src, RUN_BACKUP)
            if _pos.path.lexists(f):
                continue
            try:
                _pos.makedirs(_pos.path.dirname(f) or ".", exist_ok=True)
                try:
                    _pos.link(src, f)
                except OSError:  # another file system (a mounted results/ folder): a copy
                    import shutil

                    shutil.copy2(src, f)
                restored.append(f)
            except OSError:
                continue
    if restored:
        shown = ", ".join(x for x in sorted(restored) if not x.endswith(".sha256"))
        _psys.stderr.write(
            f"RESTORED: the run failed; {len(restored)} output(s) its failed jobs had removed are back as they were "
            f"before this run (the last good ones; the next run reruns each whose record no longer matches): {shown[:400]}"
            f" (the backup stays in {RUN_BACKUP}/ until the next run)\n"
        )


onstart:
    _PREV_ONSTART(log)
    _backup_outputs()


onerror:
    _restore_outputs()
