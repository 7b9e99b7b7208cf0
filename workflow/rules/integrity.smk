# The strict layer run while the Snakefile is parsed, before any job: the config file (YAML
# syntax and duplicate keys with line and column, the closed schema, units, cross-field rules:
# vtolstudy.configcheck) and the data package (readable, every resource hashed, present, inside
# data/, no extra or unlisted data file).  Each fault stops Snakemake with one line naming the
# key or file and what is allowed (no traceback).  No physics here.
import json as _ijson
import os as _ios
import sys as _isys

DATA_DIR = "data"
DATAPACKAGE = "data/datapackage.json"
CONFIG_SCHEMA = "workflow/schemas/config.schema.yaml"
#: files under data/ that are not data resources (documentation, the package itself, helpers)
NOT_RESOURCES = ("datapackage.json", "sources.yaml")
RESOURCE_SUFFIXES = (".csv", ".json", ".yaml", ".yml", ".txt", ".tsv")


def stop(message):
    """End the Snakemake run with a one-line message (no traceback), before any job."""
    _isys.stderr.write(f"ERROR: {message}\n")
    _isys.exit(1)


def _inside(path, root):
    real, base = _ios.path.realpath(path), _ios.path.realpath(root)
    return real == base or real.startswith(base + _ios.sep)


def read_datapackage(path=DATAPACKAGE):
    """The data package's resources [{name, path ('data/...'), sha256}], every fault named."""
    try:
        text = open(path, encoding="utf-8").read()
    except FileNotFoundError:
        stop(f"{path} is missing (restore it with git, or regenerate it: python tools/build_datapackage.py)")
    except (OSError, UnicodeDecodeError) as e:
        stop(f"{path} cannot be read ({e.__class__.__name__}: {e})")
    try:
        pkg = _ijson.loads(text)
    except _ijson.JSONDecodeError as e:
        stop(
            f"{path} line {e.lineno} column {e.colno}: not valid JSON ({e.msg}); restore it with git or "
            f"regenerate it: python tools/build_datapackage.py"
        )
    if not isinstance(pkg, dict) or not isinstance(pkg.get("resources"), list):
        stop(f"{path}: no 'resources' list; regenerate it: python tools/build_datapackage.py")
    out, seen = [], set()
    for i, r in enumerate(pkg["resources"]):
        name = r.get("name", f"#{i}") if isinstance(r, dict) else f"#{i}"
        if not isinstance(r, dict) or not isinstance(r.get("path"), str):
            stop(f"{path}: resource {name} has no 'path'; regenerate it: python tools/build_datapackage.py")
        rel = r["path"]
        full = f"{DATA_DIR}/{rel}"
        h = r.get("hash")
        if not (isinstance(h, str) and h.startswith("sha256:") and len(h) == 71):
            stop(
                f"{path}: resource '{name}' ({full}) has no sha256 hash (expected 'hash: sha256:<64 hex>'); "
                f"regenerate the package: python tools/build_datapackage.py"
            )
        if _ios.path.isabs(rel) or ".." in rel.replace("\\", _ios.sep).split(_ios.sep):
            stop(f"{path}: resource '{name}' path '{rel}' leaves data/ (no '..', no absolute path)")
        if full in seen:
            stop(f"{path}: resource path {full} is listed twice")
        seen.add(full)
        if _ios.path.lexists(full) and not _inside(full, DATA_DIR):
            stop(
                f"{full} (resource '{name}') is a symlink leading out of data/ to "
                f"{_ios.path.realpath(full)}; data files must live inside data/"
            )
        if not _ios.path.isfile(full):
            stop(
                f"data file {full} listed in {path} is missing (restore it with git; if it was removed on "
                f"purpose, drop it from data/sources.yaml and run python tools/build_datapackage.py)"
            )
        out.append({"name": name, "path": full, "sha256": h.split(":", 1)[1]})
    return out


def _unlisted_data_files(listed):
    """Data files under data/ that the package does not list, and symlinks leaving data/."""
    extra = []
    for root, dirs, files in _ios.walk(DATA_DIR):
        dirs.sort()
        for d in list(dirs):
            p = _ios.path.join(root, d)
            if _ios.path.islink(p) and not _inside(p, DATA_DIR):
                stop(f"{p} is a symlink leading out of data/ to {_ios.path.realpath(p)}; data must live inside data/")
        for f in sorted(files):
            p = _ios.path.join(root, f).replace(_ios.sep, "/")
            if _ios.path.islink(p) and not _inside(p, DATA_DIR):
                stop(f"{p} is a symlink leading out of data/ to {_ios.path.realpath(p)}; data must live inside data/")
            if root == DATA_DIR and f in NOT_RESOURCES:
                continue
            if f.endswith(RESOURCE_SUFFIXES) and p not in listed:
                extra.append(p)
    return extra


def _check_sources(listed, path="data/sources.yaml"):
    """data/sources.yaml (the provenance) and the package list the same files."""
    import yaml

    try:
        with open(path, encoding="utf-8") as f:
            spec = yaml.load(f, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
        sources = {f"{DATA_DIR}/{e['path']}" for e in spec["resources"]}
    except FileNotFoundError:
        stop(f"{path} is missing (the provenance of every data file; restore it with git)")
    except (OSError, yaml.YAMLError, KeyError, TypeError) as e:
        stop(
            f"{path} cannot be read as the list of data resources ({e.__class__.__name__}: "
            f"{' '.join(str(e).split())})"
        )
    for a, b, what in (
        (sources, listed, "not in data/datapackage.json"),
        (listed, sources, "not in data/sources.yaml"),
    ):
        extra = sorted(a - b)
        if extra:
            stop(
                f"resource {extra[0]} is {what} (the two must list the same files): run "
                f"python tools/build_datapackage.py after editing data/sources.yaml"
            )


def check_claims_content(resources):
    """Every claims table of the package checked for content (finite values and tolerances, each
    tolerance within its policy code: vtolstudy.claims.content), read with csv (no pandas at parse)."""
    import csv

    from vtolstudy.claims.content import check_claim_columns, check_claim_rows

    for r in resources:
        p = r["path"]
        if not (p.startswith("data/published/claims_") and p.endswith(".csv")):
            continue
        try:
            with open(p, newline="", encoding="utf-8-sig") as f:
                reader = csv.DictReader(f)
                rows = list(reader)
                columns = reader.fieldnames
        except (OSError, UnicodeDecodeError, csv.Error) as e:
            stop(f"{p} cannot be read as a claims table ({e.__class__.__name__}: {e})")
        try:
            check_claim_columns(columns, p)
            check_claim_rows(rows, p)
        except (ValueError, KeyError) as e:
            stop(f"{e}" if isinstance(e, ValueError) else f"{p}: missing column {e}")


def check_data_hashes(resources):
    """Every data file hashed at parse time (about 250 kB in all) against data/datapackage.json:
    an edit whose mtime was restored, or whose package was not rebuilt, is caught before any job
    (check_data, which also validates the Table Schemas, reruns only when a file looks newer)."""
    import hashlib

    for r in resources:
        with open(r["path"], "rb") as f:
            actual = hashlib.sha256(f.read()).hexdigest()
        if actual != r["sha256"]:
            stop(
                f"data file {r['path']} changed: expected sha256 {r['sha256']}, got {actual} (if the change "
                f"is deliberate, run python tools/build_datapackage.py and commit; else restore it with git)"
            )


def check_datapackage():
    resources = read_datapackage()
    listed = {r["path"] for r in resources}
    _check_sources(listed)
    check_claims_content(resources)  # first: a bad row is named even before the package is rebuilt
    check_data_hashes(resources)
    extra = _unlisted_data_files(listed)
    if extra:
        stop(
            f"{extra[0]} is not a resource of {DATAPACKAGE} (so check_data cannot hash it); add it to "
            f"data/sources.yaml and run python tools/build_datapackage.py"
            + (f" ({len(extra) - 1} more unlisted: {', '.join(extra[1:4])})" if len(extra) > 1 else "")
        )
    return resources


def check_config_text(path="config/config.yaml"):
    """YAML syntax and duplicate keys of the config file, with line and column; the bounded-input
    checks (size, alias budget); and YTE templating refused without the opt-in (issue 22): for
    config/config.yaml before Snakemake reads it, so no ?-expression of it ever runs."""
    from vtolstudy.configcheck import ConfigError, load_yaml
    from vtolstudy.configcheck.bounds import YTE_OPT_IN, check_no_yte

    try:
        text = open(path, encoding="utf-8").read()
    except OSError as e:
        stop(f"{path} cannot be read ({e.__class__.__name__}: {e})")
    except UnicodeDecodeError as e:
        stop(f"{path} is not UTF-8 text ({e})")
    try:
        check_no_yte(load_yaml(text, path), path, _ios.environ.get(YTE_OPT_IN) == "1")
    except ConfigError as e:
        stop(str(e))


_SCHEMA = {}


def config_schema():
    """The config JSON schema (parsed once per Snakemake run)."""
    if "schema" not in _SCHEMA:
        import yaml

        with open(CONFIG_SCHEMA) as f:
            _SCHEMA["schema"] = yaml.load(f, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    return _SCHEMA["schema"]


def check_config_in_place(resources):
    """The full config check (vtolstudy.configcheck.check_config); config is replaced by the
    checked config (units converted to each key's unit, the conversion recorded)."""
    from vtolstudy.configcheck import ConfigError, check_config

    try:
        checked, notes = check_config(config, config_schema(), resources=[r["path"] for r in resources])
    except ConfigError as e:
        stop(str(e))
    for n in notes:
        _isys.stderr.write(f"NOTE: {n}\n")
    config.clear()
    config.update(checked)
