"""Benchmark the whole pipeline in fresh copies of the repository (a measurement, not a test).

    python benchmarks/bench_pipeline.py                 # 3 repeats of every scenario
    python benchmarks/bench_pipeline.py --repeat 5 --cores 2
    python benchmarks/bench_pipeline.py --rev main      # a committed revision instead of the work tree
    python benchmarks/bench_pipeline.py --imports-only  # only the import time of each script

Each repeat copies the tracked files (``git ls-files``, or ``git archive REV``; never results/,
logs/ or .venv) into a new temporary folder, makes it a git repository (the artifacts record the
commit), and runs there, with ``PYTHONPATH`` set to the copy so that its own ``vtolstudy`` is used:

- ``cold``: ``snakemake --cores N`` from nothing (install excluded);
- ``noop``: the same command again (nothing to do);
- ``dry``: ``snakemake -n``;
- ``lqr_edit``: one LQR weight of ``config/config.yaml`` changed (vertigo ``Q_diag.q`` x 1.1),
  then ``snakemake --cores N`` (reruns lqr and what depends on it);
- ``variant_edit``: one variant's override changed (``vertigo.variants.thrust_command.lqr.R_diag.delta_x``
  x 1.1): reruns that variant's lqr, simulation and validation, the ablation table and the report;
- ``report_edit``: a report-only edit (``report.title`` gets a suffix): reruns only the report.

The edit scenarios also give ``html_s``: from the start of the run to the new ``report/report.html``
(its modification time), the goal "edit -> report.html updated" of issue 20.

At the end the goals of issue 20 are printed beside the measured figures (``GOALS``): scenario wall
and CPU times, and per stage the CPU time of its jobs (the import hook's process CPU).

For each scenario it prints the minimum / median / maximum of the wall time and of the CPU time of
the child processes (user + sys, ``resource.getrusage(RUSAGE_CHILDREN)``): on a shared machine the
wall time is noisy, the CPU time and the minima much less so.  Then the per-rule table from
Snakemake's ``benchmark:`` files of the cold runs (wall ``s`` and ``cpu_time``), and each script's
import time: ``python -X importtime`` of the Snakemake script preamble plus the script's
module-level imports (imports done later inside a function, such as WeasyPrint in the PDF step,
are counted where they happen, not here), with its share of the rule's wall time.

Output: the tables on stdout and ``benchmarks/out/pipeline.json`` (``--out``), format in
docs/architecture.md ("Benchmarks").
"""
from __future__ import annotations

import argparse
import ast
import csv
import io
import json
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ("cold", "noop", "dry", "lqr_edit", "variant_edit", "report_edit", "cold_variant")
#: the goals of issue 20 (on 2 cores): (label, kind, key, limit in s). kind "wall"/"cpu"/"html": a
#: scenario's median wall / CPU / time to report.html; "stage": the largest process CPU of one job
#: of the rules named; "stage_sum": the sum over the jobs of the rules named (median over repeats)
GOALS = (
    ("cold study wall", "wall", "cold", 60.0),
    ("cold study CPU", "cpu", "cold", 90.0),
    ("cold study jobs (count)", "jobs", "cold", 30),
    ("LQR weight edit -> report.html", "html", "lqr_edit", 20.0),
    ("variant override edit -> report.html", "html", "variant_edit", 10.0),
    ("report-only edit -> report.html", "html", "report_edit", 5.0),
    ("no-op", "wall", "noop", 1.5),
    ("dry run -n", "wall", "dry", 1.5),
    ("one more variant: cold CPU added", "cpu_delta", "cold_variant", 3.0),
    ("one more variant: jobs added (count)", "jobs_delta", "cold_variant", 0),
    ("simulation of any variant (CPU, largest)", "item", ("simulate", "variant_simulate"), 1.0),
    ("Sobol design (CPU, all jobs)", "stage_sum", ("uq_sobol_chunk", "uq_sobol"), 8.0),
    ("uncertainty propagation (CPU, all jobs)", "stage_sum", ("uq_chunk", "uq_gather"), 5.0),
    ("robustness (CPU)", "stage_sum", ("robustness",), 3.0),
    ("optimisation (CPU)", "stage_sum", ("optimise_transition",), 5.0),
    ("report_pdf (CPU)", "stage_sum", ("report_pdf",), 3.0),
    ("figures + HTML (CPU)", "stage_sum", ("report_figures", "report_html"), 5.0),
    ("README test command (wall)", "tests", "full", 300.0),
    ("fast test subset (wall)", "tests", "fast", 60.0),
)
#: the variant the cold_variant scenario declares on top of the config (a copy of np_cg's override:
#: its own identify ... simulate artifacts)
EXTRA_VARIANT = ("    bench_extra_variant:\n      note: \"benchmark only: one more variant (np_cg's override)\"\n"
                 "      propulsion: {hub_pitch_rate: false}\n")
#: the README's test command and the marked fast subset (timed with --tests)
TEST_COMMANDS = {"full": ["-m", "pytest", "-q"], "fast": ["-m", "pytest", "-q", "-m", "not workflow and not browser"]}
#: packages whose presence in a job's imports is reported (the heavy ones)
HEAVY = ("control", "weasyprint", "matplotlib", "pandas", "xarray", "netCDF4", "scipy.optimize",
         "scipy.integrate", "scipy.linalg", "scipy.interpolate", "frictionless", "jinja2", "jsonschema")
#: what the Snakemake script preamble imports before the script runs
PREAMBLE = ["import sys", "import pickle", "from snakemake.logging import logger",
            "from snakemake.iocontainers import Snakemake"]


# ---------------------------------------------------------------- copies of the repository
def make_copy(dest: Path, rev: str | None) -> None:
    """Tracked files of the work tree (or of ``rev``) into ``dest``, made a git repository."""
    if rev:
        tar = subprocess.run(["git", "archive", "--format=tar", rev], cwd=ROOT, check=True,
                             capture_output=True).stdout
        with tarfile.open(fileobj=io.BytesIO(tar)) as t:
            t.extractall(dest, filter="data")
    else:
        files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                               cwd=ROOT, check=True, capture_output=True, text=True).stdout.split("\0")
        for rel in sorted(f for f in files if f):
            src = ROOT / rel
            if src.is_file():
                (dest / rel).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dest / rel)
    git = ["git", "-c", "user.name=bench", "-c", "user.email=bench@localhost", "-c", "commit.gpgsign=false"]
    for cmd in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "benchmark copy"]):
        subprocess.run(git + cmd, cwd=dest, check=True, capture_output=True)


HOOK = Path(__file__).resolve().parent / "_hook"     # sitecustomize.py: per-job import timing


def job_env(copy: Path, import_dir: Path | None = None) -> dict:
    """The environment of a run in ``copy``: its own vtolstudy first on the path; with
    ``import_dir``, the import-timing hook writes one record per job there."""
    env = dict(os.environ)
    path = [str(copy)] + ([str(HOOK)] if import_dir else []) + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else [])
    env["PYTHONPATH"] = os.pathsep.join(path)
    env.pop("PYTHONPROFILEIMPORTTIME", None)
    env.pop("VTOLBENCH_IMPORT_DIR", None)
    if import_dir:
        env["VTOLBENCH_IMPORT_DIR"] = str(import_dir)
    return env


def timed(cmd: list[str], cwd: Path, import_dir: Path | None = None) -> dict:
    """Run ``cmd``; wall (s) and CPU of the children (user + sys, s)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=job_env(cwd, import_dir), capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode:
        sys.stderr.write(proc.stdout[-3000:] + proc.stderr[-3000:])
        raise SystemExit(f"benchmark: `{' '.join(cmd)}` failed in {cwd} (exit {proc.returncode})")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return {"wall_s": wall, "cpu_s": cpu, "output": proc.stdout + proc.stderr}


def edit_lqr_weight(config: Path) -> str:
    """Multiply vertigo.lqr.Q_diag.q by 1.1 in the YAML text (formatting kept); returns a label."""
    import yaml

    text = config.read_text()
    before = yaml.safe_load(text)
    m = re.search(r"^vertigo:\n(?:.*\n)*?  lqr:\n(?:.*\n)*?    Q_diag: \{[^}]*\bq: ([0-9.eE+-]+)", text, re.M)
    if not m:
        raise SystemExit("benchmark: config/config.yaml has no vertigo.lqr.Q_diag.q to edit")
    old = float(m.group(1))
    text = text[:m.start(1)] + repr(round(old * 1.1, 12)) + text[m.end(1):]
    after = yaml.safe_load(text)
    before["vertigo"]["lqr"]["Q_diag"]["q"] = after["vertigo"]["lqr"]["Q_diag"]["q"]
    assert before == after, "the edit changed more than vertigo.lqr.Q_diag.q"
    config.write_text(text)
    return f"vertigo.lqr.Q_diag.q: {old} -> {after['vertigo']['lqr']['Q_diag']['q']}"


def _edit_number(config: Path, pattern: str, factor: float, key: str, path: tuple) -> str:
    """Multiply the number that ``pattern``'s group 1 matches by ``factor``; check that only the value
    at ``path`` of the YAML changed; returns a label."""
    import yaml

    text = config.read_text()
    before = yaml.safe_load(text)
    m = re.search(pattern, text, re.M)
    if not m:
        raise SystemExit(f"benchmark: config/config.yaml has no {key} to edit")
    old = float(m.group(1))
    text = text[:m.start(1)] + repr(round(old * factor, 12)) + text[m.end(1):]
    after = yaml.safe_load(text)
    b, a = before, after
    for k in path[:-1]:
        b, a = b[k], a[k]
    b[path[-1]] = a[path[-1]]
    assert before == after, f"the edit changed more than {key}"
    config.write_text(text)
    return f"{key}: {old} -> {a[path[-1]]}"


def edit_variant_override(config: Path) -> str:
    """Multiply vertigo.variants.thrust_command.lqr.R_diag.delta_x by 1.1 (one variant's override)."""
    return _edit_number(config, r"^    thrust_command:\n(?:      .*\n)*?      lqr: \{R_diag: \{delta_x: ([0-9.eE+-]+)",
                        1.1, "vertigo.variants.thrust_command.lqr.R_diag.delta_x",
                        ("vertigo", "variants", "thrust_command", "lqr", "R_diag", "delta_x"))


def edit_report_title(config: Path) -> str:
    """Append ' (edited)' to report.title (a report-only edit)."""
    import yaml

    text = config.read_text()
    before = yaml.safe_load(text)
    m = re.search(r'^report:\n(?:.*\n)*?  title: "([^"\n]*)"', text, re.M)
    if not m:
        raise SystemExit("benchmark: config/config.yaml has no report.title to edit")
    text = text[:m.end(1)] + " (edited)" + text[m.end(1):]
    after = yaml.safe_load(text)
    before["report"]["title"] = after["report"]["title"]
    assert before == after, "the edit changed more than report.title"
    config.write_text(text)
    return f"report.title: + ' (edited)'"


EDITS = {"lqr_edit": lambda c: edit_lqr_weight(c), "variant_edit": lambda c: edit_variant_override(c),
         "report_edit": lambda c: edit_report_title(c)}


def goal_figures(result: dict) -> list[dict]:
    """Each goal of ``GOALS`` with its measured figure (median over repeats; None if not measured)."""
    out = []
    sc, rules = result.get("scenarios", {}), result.get("rules", {})
    for label, kind, key, limit in GOALS:
        val = None
        if kind in ("wall", "cpu", "html") and key in sc:
            val = sc[key][{"wall": "wall_s", "cpu": "cpu_s", "html": "html_s"}[kind]]["median"]
        elif kind == "jobs" and key in sc:
            val = sc[key].get("jobs")
        elif kind in ("cpu_delta", "jobs_delta") and key in sc and "cold" in sc:
            a, b = (sc[key]["cpu_s"]["median"], sc["cold"]["cpu_s"]["median"]) if kind == "cpu_delta" else \
                (sc[key].get("jobs"), sc["cold"].get("jobs"))
            val = None if a is None or b is None else a - b
        elif kind == "tests":
            val = (result.get("tests") or {}).get(key)
        elif kind == "item":
            items = [x["cpu_s"] for r in key for x in (result.get("batch_items") or {}).get(r, [])]
            if items:   # the batched tree: each variant's CPU inside the stage job (its BATCH_ITEM log lines)
                val = max(items)
            else:       # one job per variant: the largest job's process CPU
                cpu = [(v["process_cpu_s"]["median"] if v["process_cpu_s"]["median"] is not None
                        else v["cpu_s"]["median"]) for v in rules.values() if v["rule"] in key]
                cpu = [c for c in cpu if c is not None]
                val = max(cpu) if cpu else None
        elif kind in ("stage", "stage_sum"):
            cpu = [(v["process_cpu_s"]["median"] if v["process_cpu_s"]["median"] is not None else v["cpu_s"]["median"])
                   for v in rules.values() if v["rule"] in key]
            cpu = [c for c in cpu if c is not None]
            if cpu:
                val = max(cpu) if kind == "stage" else sum(cpu)
        out.append({"goal": label, "limit_s": limit, "measured_s": val, "unit": "jobs" if "jobs" in kind else "s",
                    "met": None if val is None else bool(val <= limit)})
    return out


def n_jobs(output: str) -> int | None:
    m = re.findall(r"(\d+) of (\d+) steps \(100%\) done", output)
    return int(m[-1][1]) if m else (0 if "Nothing to be done" in output else None)


# ---------------------------------------------------------------- per-rule table
def rule_files(copy: Path) -> dict[str, dict]:
    """{rule: {benchmark: regex of its benchmark path, script: path}} from workflow/rules/*.smk."""
    rules = {}
    for smk in sorted((copy / "workflow" / "rules").glob("*.smk")):
        blocks = re.split(r"^rule (\w+):\s*$", smk.read_text(), flags=re.M)
        for name, body in zip(blocks[1::2], blocks[2::2]):
            bench = re.search(r"^\s+benchmark:\s*\n\s+\"([^\"]+)\"", body, re.M)
            script = re.search(r"^\s+script:\s*\n\s+\"([^\"]+)\"", body, re.M)
            entry = {"script": str((smk.parent / script.group(1)).resolve().relative_to(copy)) if script else None}
            if bench:
                pattern = re.escape(bench.group(1))
                # the chain's variant directories ('' for the default): vertigo.smk {vdir}, validate {valdir}
                pattern = pattern.replace(r"\{vdir\}", "((?:variants/[a-z0-9_]+/)?)")
                pattern = pattern.replace(r"\{valdir\}", "((?:vertigo/variants/[a-z0-9_]+/)?)")
                pattern = re.sub(r"\\\{\w+\\\}", "([A-Za-z0-9_]+)", pattern)
                entry["benchmark"] = pattern
                entry["benchmark_path"] = bench.group(1)
            rules[name] = entry
    return rules


def _bench_label(path: str) -> str:
    """A job's label: its benchmark file under benchmarks/out/ without .tsv ('vertigo/variants/np_cg/simulate'):
    the stem alone is not unique since the chain's variants write benchmarks/out/vertigo/{vdir}<rule>.tsv."""
    p = Path(path)
    parts = p.with_suffix("").parts
    return "/".join(parts[2:]) if parts[:2] == ("benchmarks", "out") else p.stem


def read_benchmarks(copy: Path, rules: dict) -> dict[str, dict]:
    """{job label: {rule, s, cpu_time}} from benchmarks/out/*.tsv of a copy."""
    out = {}
    for tsv in sorted((copy / "benchmarks" / "out").rglob("*.tsv")):
        rel = str(tsv.relative_to(copy))
        rule = next((r for r, e in rules.items() if e.get("benchmark") and re.fullmatch(e["benchmark"], rel)), None)
        with tsv.open() as f:
            row = next(csv.DictReader(f, delimiter="\t"))
        out[_bench_label(rel)] = {"rule": rule, "s": float(row["s"]), "cpu_time": float(row.get("cpu_time") or "nan"),
                         "max_rss_MB": float(row.get("max_rss") or "nan")}
    return out


def read_job_records(jobs_dir: Path, rules: dict) -> list[dict]:
    """Records of the import hook (one per job), each labelled with its benchmark file stem."""
    out = []
    for f in sorted(jobs_dir.glob("*.json")):
        rec = json.loads(f.read_text())
        if rec["rule"] is None:                  # Snakemake itself, or another Python process
            out.append({**rec, "job": "(snakemake)" if "snakemake" in " ".join(rec["argv"]) else "(other python)"})
            continue
        bench = rules.get(rec["rule"], {}).get("benchmark_path")
        label = _bench_label(bench.format(**rec["wildcards"])) if bench else rec["rule"]
        out.append({**rec, "job": label})
    return out


def read_batch_items(copy: Path) -> dict[str, list[dict]]:
    """{rule: [{variant, output, cpu_s}]} from the BATCH_ITEM lines of the batched jobs' logs
    (workflow/scripts/_batch.py: each item's process CPU inside its stage job); {} for the old tree."""
    out: dict[str, list[dict]] = {}
    for log in sorted((copy / "logs").rglob("*.log")) if (copy / "logs").is_dir() else ():
        for m in re.finditer(r"BATCH_ITEM rule=(\S+) variant=(\S+) output=(\S+) cpu_s=([0-9.]+)", log.read_text()):
            out.setdefault(m.group(1), []).append({"variant": m.group(2), "output": m.group(3),
                                                   "cpu_s": float(m.group(4))})
    return out


# ---------------------------------------------------------------- import share
def import_probe(script: Path) -> str:
    """Source that does what the job does before the script's first statement that is not an
    import: the Snakemake preamble, then the script's module-level imports and sys.path edits."""
    tree = ast.parse(script.read_text())
    lines = PREAMBLE + [f"__file__ = {str(script)!r}"]
    for node in tree.body:
        if isinstance(node, (ast.Import, ast.ImportFrom)) and not (
                isinstance(node, ast.ImportFrom) and node.module == "__future__"):
            lines.append(ast.unparse(node))
        elif isinstance(node, ast.Expr) and "sys.path" in ast.unparse(node):
            lines.append(ast.unparse(node))
    lines.append("import time as _t; sys.stderr.write(f'PROBE_CPU {_t.process_time()}\\n')")
    return "\n".join(lines) + "\n"


def import_time(copy: Path, script: Path, repeat: int) -> dict:
    """Minimum over ``repeat`` fresh interpreters of the total import time of the probe (wall,
    from -X importtime, s) and of the probe's CPU time (interpreter start included, s), and the
    heavy packages it loads."""
    probe = copy / ".import_probe.py"
    probe.write_text(import_probe(script))
    best, best_cpu, heavy = None, None, set()
    for _ in range(repeat):
        proc = subprocess.run([sys.executable, "-X", "importtime", str(probe)], cwd=copy,
                              env=job_env(copy), capture_output=True, text=True)
        if proc.returncode:
            raise SystemExit(f"benchmark: the imports of {script.name} fail:\n{proc.stderr[-2000:]}")
        total = 0
        for line in proc.stderr.splitlines():
            if line.startswith("PROBE_CPU "):
                cpu = float(line.split()[1])
                best_cpu = cpu if best_cpu is None else min(best_cpu, cpu)
            m = re.match(r"import time:\s+\d+ \|\s+(\d+) \|( +)(\S+)$", line)
            if not m:
                continue
            if len(m.group(2)) == 1:                      # top level: its cumulative time
                total += int(m.group(1))
            if m.group(3) in HEAVY:
                heavy.add(m.group(3))
        best = total if best is None else min(best, total)
    probe.unlink()
    return {"import_s": best / 1e6, "import_cpu_s": best_cpu, "heavy": sorted(heavy)}


# ---------------------------------------------------------------- statistics and printing
def stats(values: list[float]) -> dict:
    vals = [v for v in values if v == v]
    if not vals:
        return {"min": None, "median": None, "max": None}
    return {"min": min(vals), "median": statistics.median(vals), "max": max(vals)}


def fmt(x, spec=".2f"):
    return "-" if x is None else format(x, spec)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs of each scenario (default 3)")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--rev", help="benchmark this git revision (git archive) instead of the work tree")
    ap.add_argument("--scenarios", default=",".join(SCENARIOS), help=f"subset of {','.join(SCENARIOS)}")
    ap.add_argument("--imports-only", action="store_true", help="only the import time of each script")
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies (their paths are printed; "
                    "results_cold/ in each: the artifacts of the cold study, for tools/compare_artifacts.py)")
    ap.add_argument("--tests", action="store_true", help="also time the README test command and the fast subset "
                    "(pytest, in the work tree; the full suite takes minutes)")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "out" / "pipeline.json"))
    args = ap.parse_args(argv)
    scenarios = [s for s in args.scenarios.split(",") if s]
    bad = sorted(set(scenarios) - set(SCENARIOS))
    if bad:
        ap.error(f"--scenarios: unknown {bad}; allowed: {', '.join(SCENARIOS)}")
    if args.imports_only:
        scenarios = []
    snake = [sys.executable, "-m", "snakemake", "--cores", str(args.cores)]
    runs = {s: [] for s in scenarios}
    per_rule: dict[str, list[dict]] = {}
    per_job: dict[str, list[dict]] = {}
    n_job = {}
    edit_labels = {}
    tmp_root = Path(tempfile.mkdtemp(prefix="vtolbench-"))
    items = {}
    try:
        for i in range(args.repeat if scenarios else 0):
            copy = tmp_root / f"run{i}"
            copy.mkdir()
            make_copy(copy, args.rev)
            rules = rule_files(copy)
            if "cold" in scenarios or not (copy / "results").exists():
                jobs_dir = copy / ".bench_imports"
                jobs_dir.mkdir()
                r = timed(snake, copy, import_dir=jobs_dir)
                for rec in read_job_records(jobs_dir, rules):
                    per_job.setdefault(rec["job"], []).append(rec)
                n_job["cold"] = n_jobs(r["output"])
                if "cold" in scenarios:
                    runs["cold"].append(r)
                for job, row in read_benchmarks(copy, rules).items():
                    per_rule.setdefault(job, []).append(row)
                if args.keep:          # the cold study's artifacts, before any edit scenario changes them
                    shutil.copytree(copy / "results", copy / "results_cold", symlinks=True)
            if i == 0:
                items = read_batch_items(copy)
            for s in scenarios:
                if s == "cold":
                    continue
                if s == "cold_variant":   # a fresh copy, one more variant declared, built from scratch
                    vcopy = tmp_root / f"variant{i}"
                    vcopy.mkdir()
                    make_copy(vcopy, args.rev)
                    cfg = vcopy / "config" / "config.yaml"
                    text = cfg.read_text()
                    anchor = "    abrupt_handover:\n"
                    if anchor not in text:
                        raise SystemExit("cold_variant: config/config.yaml has no variant abrupt_handover to insert before")
                    cfg.write_text(text.replace(anchor, EXTRA_VARIANT + anchor, 1))
                    edit_labels[s] = "vertigo.variants.bench_extra_variant declared (np_cg's override), cold study"
                    r = timed(snake, vcopy)
                    n_job[s] = n_jobs(r["output"])
                    runs[s].append(r)
                    continue
                if s in EDITS:
                    edit_labels[s] = EDITS[s](copy / "config" / "config.yaml")
                t_start = time.time()
                r = timed(snake + (["-n"] if s == "dry" else []), copy)
                if s in EDITS:
                    html = copy / "report" / "report.html"
                    r["html_s"] = html.stat().st_mtime - t_start if html.is_file() else float("nan")
                n_job[s] = n_jobs(r["output"])
                runs[s].append(r)
            print(f"repeat {i + 1}/{args.repeat}: " + ", ".join(
                f"{s} {runs[s][-1]['wall_s']:.1f} s" for s in scenarios), file=sys.stderr, flush=True)
        # import time of every script (in a fresh copy when no scenario ran)
        copy = tmp_root / "imports"
        copy.mkdir()
        make_copy(copy, args.rev)
        rules = rule_files(copy)
        missing = sorted(r for r, e in rules.items() if e.get("script") and not e.get("benchmark"))
        if missing:
            print(f"warning: rules without a benchmark: directive (not in the per-rule table): {missing}",
                  file=sys.stderr)
        imports = {}
        for rule, e in sorted(rules.items()):
            if e.get("script"):
                imports[rule] = {"script": e["script"], **import_time(copy, copy / e["script"], max(args.repeat, 3))}
    finally:
        if args.keep:
            print(f"copies kept in {tmp_root}", file=sys.stderr)
        else:
            shutil.rmtree(tmp_root, ignore_errors=True)

    result = {
        "format": "vtolstudy-bench-pipeline/1",
        "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "revision": args.rev or "work tree",
        "commit": subprocess.run(["git", "rev-parse", args.rev or "HEAD"], cwd=ROOT, capture_output=True,
                                 text=True).stdout.strip(),
        "machine": {"cpus": os.cpu_count(), "loadavg_1min": os.getloadavg()[0], "python": platform.python_version(),
                    "platform": platform.platform()},
        "cores": args.cores, "repeat": args.repeat, "edits": edit_labels,
        "scenarios": {s: {"wall_s": stats([r["wall_s"] for r in runs[s]]),
                          "cpu_s": stats([r["cpu_s"] for r in runs[s]]),
                          "html_s": stats([r.get("html_s", float("nan")) for r in runs[s]]), "jobs": n_job.get(s)}
                      for s in scenarios},
        "rules": {}, "imports": {}, "rules_without_benchmark": missing, "batch_items": items,
    }
    if args.tests:
        result["tests"] = {}
        for k, cmd in TEST_COMMANDS.items():
            t0 = time.time()
            subprocess.run([sys.executable, *cmd], cwd=ROOT, capture_output=True, text=True)
            result["tests"][k] = time.time() - t0
            result["machine"][f"loadavg_after_tests_{k}"] = os.getloadavg()[0]
    for job, rows in sorted(per_rule.items()):
        recs = per_job.get(job, [])
        result["rules"][job] = {
            "rule": recs[0]["rule"] if recs else rows[0]["rule"], "wall_s": stats([r["s"] for r in rows]),
            "cpu_s": stats([r["cpu_time"] for r in rows]),
            # from the import hook: the job's own interpreter, every import (module level or lazy)
            "process_cpu_s": stats([r["cpu_s"] for r in recs]),
            "import_cpu_s": stats([r["import_cpu_s"] for r in recs]),
            "import_wall_s": stats([r["import_wall_s"] for r in recs]),
            "import_share_cpu": stats([r["import_cpu_s"] / r["cpu_s"] for r in recs if r["cpu_s"] > 0]),
            "top_modules": sorted({m for r in recs for m in r["modules"]} & {h.split(".")[0] for h in HEAVY}),
        }
    # where the cold study's CPU goes (per repeat, from the import hook), then the median
    breakdown = []
    for i in range(len(runs.get("cold", []))):
        recs = [recs[i] for recs in per_job.values() if len(recs) > i]
        job_recs = [r for r in recs if r["rule"]]
        smk = [r for r in recs if r["job"] == "(snakemake)"]
        total = runs["cold"][i]["cpu_s"]
        breakdown.append({
            "total": total, "jobs": sum(r["cpu_s"] for r in job_recs),
            "job_imports": sum(r["import_cpu_s"] for r in job_recs),
            "report_job": sum(r["cpu_s"] for r in job_recs if r["rule"] == "report"),
            "snakemake": sum(r["cpu_s"] for r in smk), "snakemake_imports": sum(r["import_cpu_s"] for r in smk),
        })
        breakdown[-1]["other"] = total - breakdown[-1]["jobs"] - breakdown[-1]["snakemake"]
    result["cold_cpu_breakdown"] = {k: statistics.median(b[k] for b in breakdown) for k in breakdown[0]} if breakdown else {}
    for rule, imp in imports.items():
        jobs = [v for v in result["rules"].values() if v["rule"] == rule]
        wall = min((v["wall_s"]["min"] for v in jobs if v["wall_s"]["min"]), default=None)
        cpu = min((v["cpu_s"]["min"] for v in jobs if v["cpu_s"]["min"]), default=None)
        result["imports"][rule] = {**imp, "rule_wall_min_s": wall, "rule_cpu_min_s": cpu,
                                   "share": imp["import_s"] / wall if wall else None,
                                   "share_cpu": imp["import_cpu_s"] / cpu if cpu else None}

    print(f"\nvtolstudy pipeline benchmark ({result['revision']}, {result['commit'][:10]}), "
          f"{args.repeat} repeat(s), --cores {args.cores}, {os.cpu_count()} CPUs, "
          f"load {result['machine']['loadavg_1min']:.1f}")
    if scenarios:
        print(f"\n{'scenario':<10} {'jobs':>4}  {'wall min / median / max (s)':>28}  {'CPU min / median / max (s)':>28}")
        for s, v in result["scenarios"].items():
            w, c = v["wall_s"], v["cpu_s"]
            print(f"{s:<10} {fmt(v['jobs'], 'd') if v['jobs'] is not None else '-':>4}  "
                  f"{fmt(w['min']):>8} {fmt(w['median']):>8} {fmt(w['max']):>8}    "
                  f"{fmt(c['min']):>8} {fmt(c['median']):>8} {fmt(c['max']):>8}")
        for s, label in edit_labels.items():
            h = result["scenarios"][s]["html_s"]["median"]
            print(f"({s}: {label}; report.html ready after {fmt(h)} s)")
    if result["rules"]:
        print("\ncold runs, per job: Snakemake benchmark: wall and (sampled) CPU; import hook: the job "
              "interpreter's CPU, its import CPU (every import) and share, median over repeats")
        print(f"{'job (benchmark file)':<28} {'wall min/med/max (s)':>22} {'CPU min/med/max (s)':>21} "
              f"{'proc CPU':>8} {'import':>6} {'share':>6}  packages")
        for job, v in result["rules"].items():
            w, c = v["wall_s"], v["cpu_s"]
            sh = v["import_share_cpu"]["median"]
            print(f"{job:<28} {fmt(w['min']):>6} {fmt(w['median']):>7} {fmt(w['max']):>7} "
                  f"{fmt(c['min']):>6} {fmt(c['median']):>6} {fmt(c['max']):>6} "
                  f"{fmt(v['process_cpu_s']['median']):>8} {fmt(v['import_cpu_s']['median']):>6} "
                  f"{'-' if sh is None else f'{100 * sh:.0f} %':>6}  {', '.join(v['top_modules'])}")
    if result["cold_cpu_breakdown"]:
        b = result["cold_cpu_breakdown"]
        print(f"\ncold study CPU (median, s): total {b['total']:.1f} = jobs {b['jobs']:.1f} (of which imports "
              f"{b['job_imports']:.1f}, report job {b['report_job']:.1f}) + Snakemake's own process {b['snakemake']:.1f} "
              f"(imports {b['snakemake_imports']:.1f}) + other processes (shell, git) {b['other']:.1f}")
    print("\nmodule-level imports of each script (python -X importtime, fresh interpreters, minimum):")
    print(f"{'rule':<20} {'import wall (s)':>15} {'share':>6} {'import CPU (s)':>14} {'share':>6}  "
          "heavy packages loaded at start")
    for rule, v in result["imports"].items():
        share = "-" if v["share"] is None else f"{100 * v['share']:.0f} %"
        share_cpu = "-" if v["share_cpu"] is None else f"{100 * v['share_cpu']:.0f} %"
        print(f"{rule:<20} {v['import_s']:>15.2f} {share:>6} {v['import_cpu_s']:>14.2f} {share_cpu:>6}  "
              f"{', '.join(v['heavy'])}")
    result["goals"] = goal_figures(result)
    print(f"\ngoals of issue 27 (2 cores; median over repeats; stage figures: the jobs' process CPU; "
          f"load {result['machine']['loadavg_1min']:.1f}):")
    print(f"{'goal':<46} {'goal':>8} {'measured':>10}  met")
    for g in result["goals"]:
        met = "-" if g["met"] is None else ("yes" if g["met"] else "NO")
        unit = " jobs" if g["unit"] == "jobs" else " s"
        m = "-" if g["measured_s"] is None else (f"{g['measured_s']:.0f}" if g["unit"] == "jobs" else fmt(g["measured_s"]))
        print(f"{g['goal']:<46} {g['limit_s']:>8g}{unit:<5} {m:>8}  {met}")
    if not args.tests:
        print("(the test-suite goals are measured with --tests)")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    print(f"\nwritten {out}")


if __name__ == "__main__":
    main()
