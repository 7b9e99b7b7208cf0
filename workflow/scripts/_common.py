"""I/O helpers shared by the workflow scripts (files, hashes, git; no physics)."""
from __future__ import annotations

import contextlib
import errno
import hashlib
import importlib.metadata
import importlib.util
import json
import logging
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:   # not at run time: check_data writes no netCDF and need not load xarray
    import xarray as xr

# A job in the conda env of workflow/envs/vtolstudy.yaml has the dependencies but not the project: it imports
# the library from this checkout (appended: an installed vtolstudy, e.g. the editable one of .venv, wins)
if importlib.util.find_spec("vtolstudy") is None:
    sys.path.append(str(Path(__file__).resolve().parents[2]))
from vtolstudy.claims.provenance import PACKAGES, cf_attrs  # noqa: E402

if str(Path(__file__).parent) not in sys.path:  # appended, never first: 'report' must stay the package
    sys.path.append(str(Path(__file__).parent))
from _git import resolve_git_commit  # noqa: E402

PAPERS = {
    "vertigo": "001_bd6a073d72f04a84.txt: Bataille et al., Development of a VTOL mini UAV for multi-tasking missions (ISAE/ONERA)",
    "ducted": "000_27c1057f1b7fbc65.txt: Longitudinal stability of a ducted-fan VTOL fixed-wing drone",
}


_HASHES: dict = {}   # (path, size, mtime_ns) -> sha256, so a job hashes each input once


def sha256_file(path) -> str:
    st = os.stat(path)
    key = (str(path), st.st_size, st.st_mtime_ns)
    if key not in _HASHES:
        h = hashlib.sha256()
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
        _HASHES[key] = h.hexdigest()
    return _HASHES[key]


# ---------------------------------------------------------------- atomic writes, disk faults
_DISK = {errno.ENOSPC: "the disk is full", errno.EDQUOT: "the disk quota is exceeded",
         errno.EROFS: "the file system is read-only", errno.EACCES: "permission denied",
         errno.EPERM: "permission denied"}


def disk_fault(path, exc: OSError):
    """Stop the job naming the file and the disk fault (full, read-only, no permission)."""
    what = _DISK.get(exc.errno, exc.strerror or str(exc))
    fail(f"cannot write {path}: {what} ({errno.errorcode.get(exc.errno, exc.errno)}); free space or fix "
         f"the permissions, then rerun (snakemake --cores 2): the unfinished file was removed")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path next to ``path``; on success it replaces ``path`` atomically and the
    producer's hash is recorded (:func:`record_hash`); on any failure the temp file is removed.
    A full, read-only or forbidden disk stops the job with a message saying so."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        os.close(fd)
    except OSError as e:
        disk_fault(path, e)
    tmp = Path(tmp)
    try:
        yield tmp
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())   # mkstemp makes 0600: give the mode a plain open() gives
        digest = sha256_file(tmp)
        os.replace(tmp, path)
        record_hash(path, digest)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        disk_fault(path, e)
    except BaseException:
        # a writer library may hide ENOSPC (e.g. "NetCDF: HDF error"): the disk is looked at before the
        # temp file is removed (removing it frees the space that shows the disk was full: case N31)
        state = _disk_state(path.parent)
        tmp.unlink(missing_ok=True)
        if state is not None:
            disk_fault(path, state)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_csv(df, path, **kw) -> None:
    """Write a DataFrame as CSV atomically, every text cell a spreadsheet would execute made inert
    (vtolstudy.claims.content.neutral_frame: '=HYPERLINK(...)' -> "'=HYPERLINK(...)")."""
    from vtolstudy.claims.content import neutral_frame

    with atomic_path(path) as tmp:
        neutral_frame(df).to_csv(tmp, index=False, **kw)


def _disk_state(folder) -> OSError | None:
    """An OSError describing a full or read-only disk at ``folder``, else None."""
    try:
        st = os.statvfs(folder)
    except OSError as e:
        return e
    if st.f_flag & os.ST_RDONLY:
        return OSError(errno.EROFS, os.strerror(errno.EROFS))
    if st.f_bavail * st.f_frsize < (1 << 20):   # under 1 MB left: a writer's block did not fit
        return OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    if not os.access(folder, os.W_OK):
        return OSError(errno.EACCES, os.strerror(errno.EACCES))
    return None


def write_text(path, text: str) -> None:
    """Write a text file atomically (see :func:`atomic_path`)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


# ---------------------------------------------------------------- producer hashes, input guard
RULE = {"name": "?"}   # the running rule (set by setup_log)


def hash_record_path(path) -> Path:
    path = Path(path)
    return path.with_name(path.name + ".sha256")


def record_hash(path, digest: str | None = None) -> None:
    """Write <artifact>.sha256: the hash the producing rule saw (re-checked by consumers and `verify`)
    and the job's provenance (params, input hashes, script hash: vtolstudy.claims.staleness), which
    the Snakefile compares with the current config on every run (workflow/rules/provenance.smk)."""
    from vtolstudy.claims.staleness import sidecar_record

    st = Path(path).stat()
    rec = sidecar_record(str(path), digest or sha256_file(path), st.st_size, RULE["name"],
                         RULE.get("params"), RULE.get("inputs"), RULE.get("code_sha256"),
                         modules=project_modules(), mtime_ns=st.st_mtime_ns)
    side = hash_record_path(path)
    tmp = side.with_name(f".{side.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(json.dumps(rec, sort_keys=True) + "\n")
        os.replace(tmp, side)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        disk_fault(side, e)


#: the project's folder (workflow/scripts/_common.py -> the checkout)
PROJECT = Path(__file__).resolve().parents[2]
#: folders whose modules are code the job ran (issue 31): the library, the report, the shared helpers
CODE_DIRS = ("vtolstudy", "report", "workflow/scripts")


def module_key(file) -> str | None:
    """The key of a project module in a sidecar's ``modules``: its path relative to the project
    ('vtolstudy/vertigo/aero.py'), or its absolute path for a vtolstudy imported from another
    checkout (an editable install); None for any other file (site-packages, Snakemake's copy of
    the script under .snakemake/: the script is ``code_sha256``)."""
    try:
        p = Path(file).resolve()
    except (OSError, RuntimeError, TypeError):
        return None
    if p.suffix != ".py":
        return None
    try:
        rel = p.relative_to(PROJECT).as_posix()
    except ValueError:
        rel = None
    if rel is not None:
        return rel if rel.startswith(tuple(d + "/" for d in CODE_DIRS)) else None
    pkg = sys.modules.get("vtolstudy")
    pkg_dir = Path(getattr(pkg, "__file__", "") or "").resolve().parent if pkg else None
    if pkg_dir is not None and pkg_dir.name == "vtolstudy" and pkg_dir in p.parents:
        return p.as_posix()
    return None


#: {sha256 of a module's bytes: its code_digest (AST)}, one small file per version seen, so that the
#: parse-time check can tell an edit of comments alone (workflow/rules/provenance.smk)
CODE_DIGESTS = Path(".snakemake") / "vtolstudy_code"


def remember_digest(path, sha: str) -> None:
    """Store the code_digest of this version of a module (parsed once per version and folder)."""
    store = CODE_DIGESTS
    if not store.parent.is_dir() or (store / sha).is_file():
        return
    from vtolstudy.claims.staleness import code_digest

    try:
        digest = code_digest(Path(path).read_bytes())
        if digest is None:
            return
        store.mkdir(exist_ok=True)
        tmp = store / f".{sha}.{os.getpid()}.tmp"
        tmp.write_text(digest + "\n")
        os.replace(tmp, store / sha)
    except OSError:
        pass


def project_modules() -> dict:
    """{module key: sha256 of its bytes} of every project module imported by this process so far
    (sys.modules: module level and inside functions), for the sidecars (code is an input)."""
    out = {}
    for mod in list(sys.modules.values()):
        f = getattr(mod, "__file__", None)
        key = module_key(f) if f else None
        if key is not None and key not in out:
            try:
                out[key] = sha256_file(f)
            except OSError:
                continue
            remember_digest(f, out[key])
    return dict(sorted(out.items()))


def artifact_fault(path) -> str | None:
    """None if the artifact matches its producer's recorded hash (or, without a record, opens);
    else a one-line message naming the file, the rule that makes it and the command to rebuild it."""
    path = Path(path)
    side = hash_record_path(path)
    rule = None
    if side.is_file():
        try:
            rec = json.loads(side.read_text())
            rule = rec.get("rule")
        except (OSError, ValueError):
            rec = None
        if rec and sha256_file(path) == rec.get("sha256"):
            return None
        why = "does not match the sha256 its producer recorded (truncated, corrupt or edited)"
    else:
        why = None
        if path.suffix == ".nc":
            try:
                import netCDF4
                netCDF4.Dataset(path).close()
            except Exception as e:  # noqa: BLE001 - any unreadable file
                why = f"cannot be read ({' '.join(str(e).split())})"
        if why is None:
            return None
    made = f"rule {rule}" if rule and rule != "?" else "the rule that makes it"
    again = f"-R {rule}" if rule and rule != "?" else f"-R {path}"
    return f"input {path} {why}; it is made by {made}: rebuild it with `snakemake --cores 2 {again}`"


def _data_hashes(check_path) -> dict:
    try:
        rep = json.loads(Path(check_path).read_text())
        return {r["path"]: r["actual_sha256"] for r in rep["resources"]}
    except (OSError, ValueError, KeyError, TypeError):
        fail(f"{check_path} cannot be read; rebuild it with `snakemake --cores 2 -R check_data`")


def guard_inputs(snakemake) -> None:
    """Before a rule computes: every artifact input matches the hash its producer recorded, and
    every data input matches the hash check_data verified (results/data_check.json)."""
    files = [str(p) for p in snakemake.input]
    checks = [p for p in files if p.endswith("data_check.json")]
    known = _data_hashes(checks[0]) if checks else {}
    for p in files:
        if p.startswith("data/"):
            if checks and (p not in known or sha256_file(p) != known[p]):
                fail(f"data file {p} changed after check_data verified it (or is not in data/datapackage.json); "
                     f"rerun `snakemake --cores 2 -R check_data` (a deliberate change needs "
                     f"python tools/build_datapackage.py)")
        elif Path(p).is_file():
            msg = artifact_fault(p)
            if msg:
                fail(msg)


#: environment variable carrying the commit resolved once at parse time (workflow/rules/common.smk),
#: so that a job on a cluster node never needs git
COMMIT_ENV = "VTOLSTUDY_GIT_COMMIT"


#: environment variable carrying the parse-time provenance check's reasons to the jobs (JSON list)
RERUN_ENV = "VTOLSTUDY_RERUN_REASONS"


def rerun_reasons() -> list[str]:
    """The one-line reasons the parse-time provenance check gave for this run's reruns."""
    try:
        out = json.loads(os.environ.get(RERUN_ENV, "[]"))
    except ValueError:
        return []
    return [str(x) for x in out] if isinstance(out, list) else []


def git_commit() -> str:
    """The commit of the study: $VTOLSTUDY_GIT_COMMIT when set (every Snakemake job), else asked of git."""
    env = os.environ.get(COMMIT_ENV)
    if env:
        return env
    return resolve_git_commit()


def versions() -> dict:
    out = {}
    for p in PACKAGES:
        try:
            out[p] = importlib.metadata.version(p)
        except importlib.metadata.PackageNotFoundError:
            out[p] = "not installed"
    return out


def _script_sha256(snakemake) -> str | None:
    """sha256 of the running stage's script (workflow/scripts/<name>.py): Snakemake runs a copy
    named .snakemake/scripts/tmp<random>.<name>.py, whose last two name parts are the original's."""
    main = getattr(sys.modules.get("__main__"), "__file__", None)
    scriptdir = getattr(snakemake, "scriptdir", None)
    if not main or not scriptdir:
        return None
    name = ".".join(Path(main).name.split(".")[-2:])
    original = Path(scriptdir) / name
    return sha256_file(original) if original.is_file() else None


def set_job(snakemake) -> None:
    """Remember the running job (rule, params, script hash) for the sidecars it writes."""
    from vtolstudy.claims.staleness import params_record

    RULE["name"] = snakemake.rule
    try:
        RULE["params"] = params_record(dict(snakemake.params.items()))
    except (TypeError, ValueError, AttributeError):
        RULE["params"] = None
    RULE["code_sha256"] = _script_sha256(snakemake)
    RULE["inputs"] = {}


def record_inputs(snakemake) -> None:
    """The sha256 of every file input (hashed once per job: sha256_file caches), for the sidecars."""
    RULE["inputs"] = {str(p): sha256_file(p) for p in snakemake.input if Path(p).is_file()}


def setup_log(snakemake):
    """Route logging to the rule's log file (if any) and stderr, then guard the inputs
    (:func:`guard_inputs`: a corrupt artifact or a changed data file stops the job, named)."""
    set_job(snakemake)
    handlers = [logging.StreamHandler(sys.stderr)]
    if len(snakemake.log) and os.environ.get("VTOLSTUDY_LOG", "").strip().lower() != "full":
        handlers[0].setLevel(logging.WARNING)   # issue 30: a quiet terminal; the job's INFO lines are in its log
    if len(snakemake.log):
        try:
            Path(snakemake.log[0]).parent.mkdir(parents=True, exist_ok=True)
            handlers.append(logging.FileHandler(snakemake.log[0], mode="w"))
        except OSError as e:
            disk_fault(snakemake.log[0], e)
    logging.basicConfig(level=logging.INFO, handlers=handlers, force=True,
                        format="%(levelname)s %(name)s: %(message)s")
    guard_inputs(snakemake)
    record_inputs(snakemake)
    return logging.getLogger(snakemake.rule)


def provenance(snakemake, title: str, vehicle: str, config_slice) -> dict:
    """CF + provenance attributes for an artifact written by this rule."""
    inputs = {str(p): sha256_file(p) for p in snakemake.input if Path(p).is_file()}
    return cf_attrs(
        title=title,
        source=f"vtolstudy rule '{snakemake.rule}'",
        references=PAPERS.get(vehicle, ""),
        history=f"written by workflow rule {snakemake.rule}",
        commit=git_commit(),
        config_slice=config_slice,
        input_hashes=inputs,
        versions=versions(),
    )


def write_nc(ds: xr.Dataset, path, attrs: dict) -> None:
    """Write a netCDF4 file (never the NETCDF3 fallback) atomically, with the CF metadata of
    vtolstudy.claims.cf: a structured global attribute (list, tuple, dict, or its Python repr) as JSON
    text, a ``<name>_units`` companion for each numeric global attribute of known unit, a ``units`` text
    describing per-element units moved to ``units_comment``, no ``_FillValue`` on coordinates."""
    from vtolstudy.claims import cf

    ds = ds.copy()
    ds.attrs.update(attrs)
    for k, v in list(ds.attrs.items()):
        if isinstance(v, (dict, list, tuple)):
            ds.attrs[k] = cf.json_attribute(v)
        elif isinstance(v, bool):
            ds.attrs[k] = int(v)
        else:
            ds.attrs[k] = cf.structured_as_json(v)
    ds.attrs.update(cf.attribute_units(ds.attrs))
    for name in list(ds.variables):
        var = ds[name]
        var.attrs = cf.split_units(var.attrs)
        if var.dtype.kind in "OSU":  # text labels (state names, cases): dimensionless by nature
            var.attrs.setdefault("units", "1")
            var.attrs.setdefault("long_name", f"{name} label")
    encoding = {name: {"_FillValue": None} for name in ds.coords if ds[name].dtype.kind in "iufc"}
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)


def fail(message: str):
    """Stop the job with a one-line message for the user (no traceback)."""
    sys.stderr.write(f"ERROR: {message}\n")
    sys.exit(1)
