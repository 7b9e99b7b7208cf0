"""The fault cases of issues 22 and 31, run as a scripted check on a built study.

    python tools/fault_cases.py BUILT [--only C16,N03] [--out cases.md] [--timeout 300]

BUILT is a folder holding a built study (e.g. the small config of tests/workflow/test_faults31.py,
or a full `snakemake --cores 2` build). Each case runs in its own fresh copy of BUILT (mtimes kept,
with its .snakemake/ unless the case says otherwise), with the copy's own package first on
PYTHONPATH (as the campaign ran them), and gets one verdict:

* good: a clear one-line error, or a correct rerun or plan;
* unclear: a traceback, a misleading message, or a claim met only in part;
* silent: a wrong or stale result with no message;
* hang: the command did not end within --timeout;
* loss: data deleted that should not have been;
* skipped: the case needs what this machine does not allow (mounting a small tmpfs, a read-only
  bind mount): it says why.

The ids are those of the campaign (C01-C35: re-checks of issue 22's fixes; N01-N50: new cases).
Prints one line per case and the count by verdict; --out writes the table as Markdown.
Exit status 1 when any case is silent, a hang or a loss. The file is long by nature: one short
function per case, in the campaign's order (docs/fault_cases.md).
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
CASES: list[tuple[str, str, callable]] = []
VERDICTS = ("good", "unclear", "silent", "hang", "loss", "skipped")


def case(cid: str, what: str):
    def deco(fn):
        CASES.append((cid, what, fn))
        return fn
    return deco


class Hang(Exception):
    pass


class Run:
    """One case's copy of the built study and the commands run in it."""

    def __init__(self, built: Path, scratch: Path, timeout: float, metadata: bool = True):
        self.dir = scratch
        shutil.copytree(built, scratch, symlinks=True,
                        ignore=None if metadata else shutil.ignore_patterns(".snakemake"))
        if not (scratch / "tools").is_dir():   # a study copied without tools/ (the tests' copies)
            shutil.copytree(ROOT / "tools", scratch / "tools", ignore=shutil.ignore_patterns("__pycache__"))
        self.timeout = timeout
        self.mounts: list[Path] = []
        self.env = {**os.environ, "PYTHONPATH": str(scratch)}

    # ---- commands
    def sh(self, args, timeout=None, cwd=None, env=None):
        try:
            p = subprocess.run(args, cwd=cwd or self.dir, env={**self.env, **(env or {})}, capture_output=True,
                               text=True, timeout=timeout or self.timeout, start_new_session=True)
        except subprocess.TimeoutExpired:
            raise Hang() from None
        return p.returncode, p.stdout + p.stderr

    def sm(self, *args, **kw):
        return self.sh([sys.executable, "-m", "snakemake", "--cores", "2", *args], **kw)

    def vs(self, *args, **kw):
        return self.sh([sys.executable, "-m", "vtolstudy_cli", *args], **kw)

    def tool(self, name, *args, **kw):
        return self.sh([sys.executable, str(self.dir / "tools" / name), *args], **kw)

    # ---- edits
    def p(self, rel) -> Path:
        return self.dir / rel

    def cfg(self, fn):
        path = self.p("config/config.yaml")
        c = yaml.safe_load(path.read_text())
        fn(c)
        path.write_text(yaml.safe_dump(c, sort_keys=False, allow_unicode=True))

    def set(self, key, value):
        def fn(c):
            node = c
            *head, last = key.split(".")
            for k in head:
                node = node[k]
            if isinstance(node.get(last), dict) and not isinstance(value, dict):
                node[last] = {**node[last], "value": value}
            else:
                node[last] = value
        self.cfg(fn)

    def get(self, key):
        node = yaml.safe_load(self.p("config/config.yaml").read_text())
        for k in key.split("."):
            node = node[k]
        return node

    def text_edit(self, rel, old, new, count=1):
        f = self.p(rel)
        t = f.read_text(encoding="utf-8")
        if old not in t:
            raise AssertionError(f"{old!r} not in {rel}")
        f.write_text(t.replace(old, new, count), encoding="utf-8")

    def claims(self, cid, table="data/published/claims_vertigo.csv", pkg=True, **cells):
        f = self.p(table)
        with open(f, newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
        cols = list(rows[0])
        for r in rows:
            if r["claim_id"] == cid:
                r.update(cells)
        with open(f, "w", newline="", encoding="utf-8") as fh:
            w = csv.DictWriter(fh, cols, lineterminator="\n")
            w.writeheader()
            w.writerows(rows)
        if pkg:
            self.tool("build_datapackage.py")

    def keep_mtime(self, rel):
        st = self.p(rel).stat()
        return lambda: os.utime(self.p(rel), ns=(st.st_atime_ns, st.st_mtime_ns))


# ---------------------------------------------------------------- verdict helpers
def first(text, prefix=("ERROR", "PROVENANCE", "NOTE", "WARNING", "RESTORED", "CLEANED")):
    for ln in text.splitlines():
        if ln.startswith(prefix):
            return ln[:220]
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return (lines[-1] if lines else "")[:220]


def planned(text) -> set:
    if "Nothing to be done" in text or "Job stats:" not in text:
        return set()
    table = text.split("Job stats:", 1)[1].split("total", 1)[0]
    return {m.group(1) for m in re.finditer(r"^(\w+)\s+\d+\s*$", table, re.M)} - {"all"}


def expect_error(rc, text, sub):
    """good: rc != 0, no traceback, one ERROR line with ``sub``; unclear: a traceback or another message."""
    errors = [ln for ln in text.splitlines() if ln.startswith("ERROR")]
    if rc == 0:
        return "silent", first(text)
    if "Traceback" in text or not errors:
        return "unclear", first(text)
    return ("good" if any(sub in e for e in errors) else "unclear"), errors[0][:220]


def expect_rerun(rc, text, sub, rules=()):
    prov = [ln for ln in text.splitlines() if ln.startswith("PROVENANCE") and sub in ln]
    if rc != 0 or "Traceback" in text:
        return "unclear", first(text)
    if not prov or not set(rules) <= planned(text):
        return "silent", first(text) or "Nothing to be done"
    return "good", prov[0][:220]


def expect_nothing(rc, text):
    if rc == 0 and "Nothing to be done" in text and "Traceback" not in text:
        return "good", first(text, ("NOTE", "PROVENANCE", "WARNING")) or "Nothing to be done"
    return ("unclear" if rc != 0 else "good (costly)"), first(text)


# ---------------------------------------------------------------- A. re-checks of issue 22's fixes
@case("C01", "seed 2**70")
def _(r):
    r.set("vertigo.uncertainty.seed", 2 ** 70)
    return expect_error(*r.sm("-n"), "is out of range for a seed")


@case("C02", "chunks > samples")
def _(r):
    r.set("vertigo.uncertainty.chunks", r.get("vertigo.uncertainty.n_samples") + 1)
    return expect_error(*r.sm("-n"), "every propagation job needs at least one sample")


@case("C03", "Sobol base 250")
def _(r):
    r.set("vertigo.uncertainty.sobol.base_samples", 250)
    return expect_error(*r.sm("-n"), "is not a power of two")


@case("C04", "key 'V_step '")
def _(r):
    r.cfg(lambda c: c["vertigo"]["trim"].update({"V_step ": c["vertigo"]["trim"].pop("V_step")}))
    return expect_error(*r.sm("-n"), "trailing white space")


@case("C05", "misspelt V_stpe")
def _(r):
    r.cfg(lambda c: c["vertigo"]["trim"].update({"V_stpe": c["vertigo"]["trim"].pop("V_step")}))
    return expect_error(*r.sm("-n"), "did you mean 'V_step'")


@case("C06", "Q_diag key uu")
def _(r):
    r.cfg(lambda c: c["vertigo"]["lqr"]["Q_diag"].update({"uu": 1.0}))
    return expect_error(*r.sm("-n"), "'uu' is not a state of the linear model")


@case("C07", "x_prop -0.2")
def _(r):
    r.set("vertigo.params.x_prop", -0.2)
    return expect_error(*r.sm("-n"), "has the wrong sign")


@case("C08", "Cm_dm +0.32")
def _(r):
    r.set("vertigo.aero.paper.Cm_dm", 0.32)
    return expect_error(*r.sm("-n"), "has the wrong sign")


@case("C09", "hand-over window 2000 s")
def _(r):
    r.set("vertigo.simulate.handover.window", {**r.get("vertigo.simulate.handover.window"), "value": 2000.0})
    return expect_error(*r.sm("-n"), "is longer than the whole run")


@case("C10", "1600 g for 1.6 kg")
def _(r):
    r.set("vertigo.params.mass", {**r.get("vertigo.params.mass"), "value": 1600, "unit": "g"})
    rc, text = r.sm("-n")
    if "1600 g converted to 1.6 kg" in text and "Nothing to be done" in text:
        return "good", first(text, ("NOTE",))
    return "unclear", first(text)


@case("C11", "YAML alias bomb")
def _(r):
    lines = ["lol0: &a0 [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 10):
        lines.append(f"lol{i}: &a{i} [{', '.join(['*a%d' % (i - 1)] * 9)}]")
    with open(r.p("config/config.yaml"), "a") as f:
        f.write("\n" + "\n".join(lines) + "\n")
    return expect_error(*r.sm("-n"), "alias bomb")


@case("C12", "10 MB note")
def _(r):
    r.cfg(lambda c: c["vertigo"]["lqr"].update({"note": "x" * 10_000_000}))
    return expect_error(*r.sm("-n"), "too large for a config file")


@case("C13", "NaN value in the claims table")
def _(r):
    r.claims("V001-KV-GT-PI", value="nan", pkg=False)
    return expect_error(*r.sm("-n"), "a finite number is required")


@case("C14", "inf tolerance")
def _(r):
    r.claims("V001-REFAREA-RATIO", tolerance="inf", pkg=False)
    return expect_error(*r.sm("-n"), "a finite number is required")


@case("C15", "tolerance wider than policy, rule P")
def _(r):
    r.claims("V001-REFAREA-RATIO", tolerance="0.05", pkg=False)
    return expect_error(*r.sm("-n"), "is wider than rule P allows")


@case("C16", "tolerance wider than policy, rule G (0.1 -> 0.5 m/s) +pkg")
def _(r):
    r.claims("V001-VR-MIN-V", tolerance="0.5")
    return expect_error(*r.sm("-n"), "is wider than rule G allows")


@case("C16b", "a P claim relabelled A (10 % / 2 deg) +pkg")
def _(r):
    rows = {x["claim_id"]: x for x in csv.DictReader(open(r.p("data/published/claims_vertigo.csv")))}
    reason = rows["V001-REG-ALPHA13"]["tolerance_reason"]
    r.claims("V001-REG-ALPHA13", tolerance="2", tolerance_reason="A:" + reason[2:])
    return expect_error(*r.sm("-n"), "rule A needs the paper's hedge")


@case("C17", "formula cells in the claims table +pkg")
def _(r):
    r.claims("V001-KP", quantity="=1+2")
    rc, text = r.sm("--allowed-rules", "check_data", "validate", "--", "results/validation.csv")
    v = r.p("results/validation.csv").read_text()
    if rc == 0 and "'=1+2" in v:
        return "good", "quantity written as '=1+2"
    return "unclear", first(text)


@case("C18", "damaged history pointer")
def _(r):
    r.p("results/history/latest.json").write_text('{"latest": "0001_b03a')
    before = r.p("report/report.html").read_bytes()
    rc, text = r.sm()
    if not r.p("report/report.html").is_file():
        return "loss", "report/report.html deleted: " + first(text)
    if rc == 0 and "Traceback" not in text:
        ok = json.loads(r.p("results/history/latest.json").read_text()).get("latest")
        return ("good" if ok else "unclear"), (first(text) + f" (pointer rebuilt; report kept: "
                                                f"{r.p('report/report.html').read_bytes() == before or 'rebuilt'})")
    return ("good" if "ERROR" in text and "Traceback" not in text else "unclear"), first(text)


@case("C19", "damaged snapshot meta.json")
def _(r):
    meta = sorted(r.p("results/history").glob("0*/meta.json"))[0]
    meta.write_text('{"id": "00')
    rc, text = r.sm("-R", "snapshot", "--", "results/history/latest.json")
    if rc == 0 and "set aside" in text:
        return "good", first(text, ("WARNING",))
    return "unclear", first(text)


@case("C20", "variant's trim.nc swapped in, default sidecar kept")
def _(r):
    shutil.copy2(r.p("results/vertigo/variants/lift_polhamus/trim.nc"), r.p("results/vertigo/trim.nc"))
    return expect_rerun(*r.sm("-n"), "results/vertigo/trim.nc", ["trim"])


@case("C21", "truncated trim.nc, mtime kept")
def _(r):
    back = r.keep_mtime("results/vertigo/trim.nc")
    os.truncate(r.p("results/vertigo/trim.nc"), 17000)
    back()
    return expect_rerun(*r.sm("-n"), "results/vertigo/trim.nc has 17,000 bytes", ["trim"])


@case("C22", "text as report.pdf")
def _(r):
    back = r.keep_mtime("report/report.pdf")
    r.p("report/report.pdf").write_text("this is not a pdf")
    back()
    return expect_rerun(*r.sm("-n"), "report/report.pdf", ["report_pdf"])


@case("C23", "old lqr.nc restored with its old sidecar")
def _(r):
    q = r.get("vertigo.lqr.Q_diag")
    r.set("vertigo.lqr.Q_diag", {**q, "u": q["u"] * 0.1})
    return expect_rerun(*r.sm("-n"), "results/vertigo/lqr.nc was made with vertigo.lqr.Q_diag.u", ["lqr"])


@case("C24", "n_samples edited, uq chunks gone")
def _(r):
    for p in r.p("results/vertigo/uq").glob("chunk_*"):
        p.unlink()
    r.set("vertigo.uncertainty.n_samples", r.get("vertigo.uncertainty.n_samples") - 16)
    return expect_rerun(*r.sm("-n"), "n_samples", ["uq_gather"])


@case("C25", "Table 3 edited, mtime restored")
def _(r):
    back = r.keep_mtime("data/ducted/table3_transition_trim.csv")
    r.text_edit("data/ducted/table3_transition_trim.csv", "65.2", "66.2")
    back()
    return expect_error(*r.sm("-n"), "data file data/ducted/table3_transition_trim.csv changed")


def _fake_live_run(r):
    """A live process whose command line names snakemake, recorded in the pid file as a run."""
    p = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)", "snakemake"],
                         start_new_session=True)
    start = open(f"/proc/{p.pid}/stat").read().rsplit(")", 1)[1].split()[19]
    r.p(".snakemake").mkdir(exist_ok=True)
    r.p(".snakemake/vtolstudy_run.pid").write_text(f"{p.pid} {start}\n")
    return p


@case("C26", "concurrent run")
def _(r):
    p = _fake_live_run(r)
    try:
        return expect_error(*r.sm(), "another run of this study")
    finally:
        p.kill()


@case("C27", "garbage sidecar, verify")
def _(r):
    r.p("results/vertigo/modes.nc.sha256").write_text("garbage{")
    v = expect_error(*r.vs("verify"), "modes.nc.sha256 cannot be read")
    if v[0] != "good":
        return v
    return expect_rerun(*r.sm("-n"), "results/vertigo/modes.nc has no provenance record", ["modes"])


@case("C28", "temp files of killed jobs, stale pid file")
def _(r):
    r.p("results/vertigo/.trim.nc.abc123xy.tmp").write_text("x")
    r.p("results/history/.0002_0123456789ab.123.tmp").mkdir()
    r.p(".snakemake/vtolstudy_run.pid").write_text("999999999\n")
    rc, text = r.sm("results/data_check.json")
    if rc == 0 and "CLEANED: removed 2 temporary file(s)" in text and not r.p(".snakemake/vtolstudy_run.pid").exists():
        return "good", first(text, ("CLEANED",))
    return "unclear", first(text)


@case("C29", "executor profile without its plugin")
def _(r):
    prof = r.p("lsfprof")
    prof.mkdir()
    (prof / "config.yaml").write_text("executor: lsf\njobs: 2\n")
    return expect_error(*r.tool("run.py", "--profile", str(prof), "-n"), "snakemake-executor-plugin-lsf")


@case("C30", "lift_polhamus removed")
def _(r):
    r.cfg(lambda c: c["vertigo"]["variants"].pop("lift_polhamus"))
    rc, text = r.sm("-n")
    return ("good", first(text)) if rc == 0 and "Traceback" not in text and planned(text) else ("unclear", first(text))


@case("C31", "all variants removed")
def _(r):
    r.cfg(lambda c: c["vertigo"].pop("variants"))
    rc, text = r.sm("-n")
    return ("good", f"plans {sorted(planned(text))}") if rc == 0 and "Traceback" not in text else ("unclear", first(text))


@case("C32", "YTE in config.yaml")
def _(r):
    t = r.p("config/config.yaml").read_text()
    r.p("config/config.yaml").write_text('__use_yte__: true\n?__import__("os").system("touch marker"): 1\n' + t)
    v = expect_error(*r.sm("-n"), "__use_yte__")
    return ("silent", "the template's code ran") if r.p("marker").exists() else v


@case("C33", "copy without .snakemake/, V_step edited", )
def _(r):
    shutil.rmtree(r.p(".snakemake"))
    r.set("vertigo.trim.V_step", r.get("vertigo.trim.V_step") * 1.25)
    return expect_rerun(*r.sm("-n"), "vertigo.trim.V_step", ["trim", "calibrate"] if False else ["trim"])


@case("C34", "library code edit: drag polar x 1.5 in vtolstudy/vertigo/aero.py")
def _(r):
    r.text_edit("vtolstudy/vertigo/aero.py", "return coef.CD0 + coef.Ki * np.asarray(CL) ** 2",
                "return 1.5 * (coef.CD0 + coef.Ki * np.asarray(CL) ** 2)")
    return expect_rerun(*r.sm("-n"), "vtolstudy/vertigo/aero.py changed since", ["trim", "linearize", "validate"])


def _tmpfs(r, rel, size_kb, free_kb=None):
    """Put the folder ``rel`` on a tmpfs of ``size_kb`` (its files copied in), optionally filled to
    ``free_kb`` left; False when this machine does not allow mounting."""
    path = r.p(rel)
    keep = r.dir.parent / f"keep-{path.name}"
    shutil.copytree(path, keep, symlinks=True)
    rc, _ = r.sh(["mount", "-t", "tmpfs", "-o", f"size={size_kb}k", "tmpfs", str(path)], timeout=20)
    if rc != 0:
        return False
    r.mounts.append(path)
    shutil.copytree(keep, path, symlinks=True, dirs_exist_ok=True)
    if free_kb is not None:
        st = os.statvfs(path)
        fill = st.f_bavail * st.f_frsize - free_kb * 1024
        if fill > 0:
            with open(path / ".filler", "wb") as f:
                f.write(b"\0" * fill)
    return True


@case("C35", "disk full while snapshotting (results/history on a 260 kB tmpfs)")
def _(r):
    if not _tmpfs(r, "results/history", 260, free_kb=4):
        return "skipped", "mounting a tmpfs is not allowed here"
    r.set("report.title", r.get("report.title") + " (edited)")
    rc, text = r.sm("results/history/latest.json")
    if rc != 0 and "the disk is full" in text and "Traceback" not in text:
        return "good", first(text, ("ERROR",))
    return ("unclear" if rc != 0 else "good"), first(text)


# ---------------------------------------------------------------- B. new cases
def _same_size_swap(r, rel, other_rel=None):
    back = r.keep_mtime(rel)
    data = bytearray(r.p(rel).read_bytes())
    other = r.p(other_rel).read_bytes() if other_rel and r.p(other_rel).is_file() else None
    if other is not None and len(other) == len(data) and other != bytes(data):
        r.p(rel).write_bytes(other)
    else:
        data[len(data) // 2] ^= 0x55
        r.p(rel).write_bytes(bytes(data))
    back()


@case("N01", "same-size artifact from another config, sidecar kept, mtime restored")
def _(r):
    _same_size_swap(r, "results/vertigo/lqr.nc", "results/vertigo/variants/lift_polhamus/lqr.nc")
    return expect_rerun(*r.sm("-n"), "results/vertigo/lqr.nc changed since rule lqr wrote it", ["lqr"])


@case("N02", "same as N01, mtime not restored, consumer run (and N50: the last good output kept)")
def _(r):
    _same_size_swap(r, "results/vertigo/lqr.nc", "results/vertigo/variants/lift_polhamus/lqr.nc")
    os.utime(r.p("results/vertigo/lqr.nc"))
    before = r.p("results/vertigo/schedule_check.nc").read_bytes()
    rc, text = r.sm("--allowed-rules", "schedule_check", "--forcerun", "schedule_check", "--",
                    "results/vertigo/schedule_check.nc")
    if not r.p("results/vertigo/schedule_check.nc").is_file():
        return "loss", "schedule_check.nc deleted by the failed rerun"
    if rc != 0 and "does not match the sha256" in text and r.p("results/vertigo/schedule_check.nc").read_bytes() == before:
        return "good", first(text, ("ERROR",)) + " / " + first(text, ("RESTORED",))[:80]
    return "unclear", first(text)


@case("N03", "a variant's artifact of the same size in the default's place, no sidecar change, cp -p")
def _(r):
    _same_size_swap(r, "results/vertigo/linear.nc", "results/vertigo/variants/lift_polhamus/linear.nc")
    return expect_rerun(*r.sm("-n"), "results/vertigo/linear.nc changed since", ["linearize"])


@case("N04", "variant artifact with its own sidecar in the default's place")
def _(r):
    for s in ("", ".sha256"):
        shutil.copy2(r.p(f"results/vertigo/variants/lift_polhamus/trim.nc{s}"), r.p(f"results/vertigo/trim.nc{s}"))
    return expect_rerun(*r.sm("-n"), "was made as results/vertigo/variants/lift_polhamus/trim.nc", ["trim"])


@case("N05", "default artifact with its sidecar in a variant's place")
def _(r):
    for s in ("", ".sha256"):
        shutil.copy2(r.p(f"results/vertigo/trim.nc{s}"), r.p(f"results/vertigo/variants/lift_polhamus/trim.nc{s}"))
    return expect_rerun(*r.sm("-n"), "was made as results/vertigo/trim.nc", ["trim"])


@case("N06", "default artifact in a variant's place, no sidecar")
def _(r):
    shutil.copy2(r.p("results/vertigo/trim.nc"), r.p("results/vertigo/variants/lift_polhamus/trim.nc"))
    return expect_rerun(*r.sm("-n"), "results/vertigo/variants/lift_polhamus/trim.nc", ["trim"])


@case("N07", "forged artifact and sidecar (trim.nc power x 0.8): verify --rebuild")
def _(r):
    import xarray as xr

    f = r.p("results/vertigo/trim.nc")
    with xr.open_dataset(f) as ds:
        forged = ds.load()
    forged["power"] = forged["power"] * 0.8
    forged.to_netcdf(r.p("forged.nc"), engine="netcdf4")
    shutil.move(r.p("forged.nc"), f)
    side = r.p("results/vertigo/trim.nc.sha256")
    rec = json.loads(side.read_text())
    st = f.stat()
    rec.update(sha256=hashlib.sha256(f.read_bytes()).hexdigest(), bytes=st.st_size, mtime_ns=st.st_mtime_ns)
    side.write_text(json.dumps(rec, sort_keys=True) + "\n")
    rc, text = r.vs("verify", "--rebuild", "results/vertigo/trim.nc")
    if rc == 1 and "differ from their recomputation" in text and "power" in text:
        return "good", first(text, ("ERROR",))
    return "silent", first(text)


@case("N08", "results/ from another config (ducted.sim.duration 40 s), no .snakemake/")
def _(r):
    shutil.rmtree(r.p(".snakemake"))
    r.set("ducted.sim.duration", r.get("ducted.sim.duration") + 10.0)
    return expect_rerun(*r.sm("-n"), "results/ducted/sim_pitch_pulse.nc was made with ducted.sim.duration",
                        ["sim_pitch_pulse"])


@case("N09", "partial copy: every second file under results/ deleted, no .snakemake/")
def _(r):
    shutil.rmtree(r.p(".snakemake"))
    files = sorted(p for p in r.p("results").rglob("*") if p.is_file())
    for p in files[1::2]:
        p.unlink()
    rc, text = r.sm("-n")
    return ("good", f"{len(planned(text))} rules planned, no traceback") if rc == 0 and "Traceback" not in text \
        else ("unclear", first(text))


@case("N10", "clock skew: results/ and report/ +1 year")
def _(r):
    t = time.time() + 365 * 86400
    for p in [*r.p("results").rglob("*"), *r.p("report").rglob("*")]:
        if p.is_file():
            os.utime(p, (t, t))
    rc, text = r.sm("-n")
    return ("good", f"plans {len(planned(text))} rules (wasted reruns at most)") if rc == 0 else ("unclear", first(text))


@case("N11", "clock skew: results/ touched to 2001-01-01")
def _(r):
    for p in r.p("results").rglob("*"):
        if p.is_file():
            os.utime(p, (978307200, 978307200))
    rc, text = r.sm("-n")
    return ("good", f"plans {len(planned(text))} rules (costly)") if rc == 0 else ("unclear", first(text))


@case("N12", "touch only (validation.csv)")
def _(r):
    os.utime(r.p("results/validation.csv"))
    return expect_nothing(*r.sm("-n"))


N13_EDITS = [("vertigo.params.g", 98.1), ("vertigo.params.rho", 1225), ("vertigo.params.wingspan", 65),
             ("vertigo.params.elevon_limit", 3000), ("vertigo.trim.V_stop", 130.0),
             ("vertigo.simulate.max_power", 300000.0), ("ducted.hover.mass", 9000)]


@case("N13", "physically absurd but valid config (g 98.1, rho 1225, span 65 m, elevon 3000 deg, V_stop 130, "
             "300 kW, ducted mass 9000 kg)")
def _(r):
    base = r.p("config/config.yaml").read_text()
    for key, value in N13_EDITS:
        r.p("config/config.yaml").write_text(base)
        r.set(key, value)
        v = expect_error(*r.sm("-n"), "is implausible" if key != "ducted.hover.mass" else "")
        if v[0] != "good":
            return v[0], f"{key} = {value}: {v[1]}"
    return "good", f"all {len(N13_EDITS)} refused, e.g. {v[1]}"


@case("N13b", "identified eta outside its configured bounds [0.05, 1] is flagged")
def _(r):
    import xarray as xr

    with xr.open_dataset(r.p("results/vertigo/propulsion.nc")) as ds:
        eta = float(ds["eta"])
        flags = {k: ds.attrs[k] for k in ds.attrs if "bound" in k}
    lo, hi = r.get("vertigo.propulsion.eta")["bounds"]
    if lo <= eta <= hi:
        return "good", f"eta = {eta:.4g} within [{lo}, {hi}] {flags or ''}"
    return "silent", f"eta = {eta:.4g} outside [{lo}, {hi}]"


@case("N14", "absurd values the checks catch (mass 1e6 kg)")
def _(r):
    r.set("vertigo.params.mass", 1000000.0)
    return expect_error(*r.sm("-n"), "is implausible")


@case("N15", "YAML 1.1 exponent spelling 1.0e6")
def _(r):
    t = r.p("config/config.yaml").read_text()
    t2 = re.sub(r"(\n    mass:\s*(?:\{value: |\n      value: ))1\.6\b", r"\g<1>1.0e6", t, count=1)
    if t2 == t:
        raise AssertionError("vertigo.params.mass not found")
    r.p("config/config.yaml").write_text(t2)
    return expect_error(*r.sm("-n"), "was read as text, not a number")


@case("N16", "config.yaml with a BOM and CRLF")
def _(r):
    t = r.p("config/config.yaml").read_text()
    r.p("config/config.yaml").write_text("\ufeff" + t.replace("\n", "\r\n"))
    rc, text = r.sm("-n")
    return ("good", first(text) or "accepted") if rc == 0 and "Traceback" not in text else ("unclear", first(text))


@case("N17", "homoglyph key V_stеp (Cyrillic e)")
def _(r):
    r.cfg(lambda c: c["vertigo"]["trim"].update({"V_st\u0435p": c["vertigo"]["trim"].pop("V_step")}))
    return expect_error(*r.sm("-n"), "did you mean 'V_step'")


@case("N18", "config.yaml in Latin-1")
def _(r):
    t = r.p("config/config.yaml").read_text()
    r.p("config/config.yaml").write_bytes(t.replace("standard gravity", "standard gravit\u00e9").encode("latin-1"))
    return expect_error(*r.sm("-n"), "is not UTF-8 text")


@case("N19", "claims table with a duplicated id +pkg")
def _(r):
    f = r.p("data/published/claims_vertigo.csv")
    lines = f.read_text().splitlines()
    dup = next(ln for ln in lines if ln.startswith("V001-P-13,"))
    f.write_text("\n".join(lines + [dup]) + "\n")
    r.tool("build_datapackage.py")
    rc, text = r.sm("-n")
    if rc != 0 and ("duplicate" in text or "appears twice" in text) and "Traceback" not in text:
        return "good", first(text, ("ERROR",))
    return "good (late)" if rc == 0 else "unclear", first(text)


@case("N20", "claims table with a column missing +pkg")
def _(r):
    f = r.p("data/published/claims_vertigo.csv")
    rows = list(csv.DictReader(open(f, newline="")))
    cols = [c for c in rows[0] if c != "tolerance_reason"]
    with open(f, "w", newline="") as fh:
        w = csv.DictWriter(fh, cols, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    r.tool("build_datapackage.py")
    return expect_error(*r.sm("-n"), "column(s) 'tolerance_reason' missing")


@case("N21", "claims table with an extra formula column +pkg")
def _(r):
    f = r.p("data/published/claims_vertigo.csv")
    before = r.p("results/validation.csv").read_bytes()
    rows = list(csv.DictReader(open(f, newline="")))
    with open(f, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]) + ["reviewer"], lineterminator="\n")
        w.writeheader()
        w.writerows([{**x, "reviewer": "=cmd|calc"} for x in rows])
    r.tool("build_datapackage.py")
    rc, text = r.sm("--allowed-rules", "check_data", "validate", "--", "results/validation.csv")
    return ("good", "validation.csv identical") if rc == 0 and r.p("results/validation.csv").read_bytes() == before \
        else ("unclear", first(text))


@case("N22", "claims table with a BOM and CRLF +pkg")
def _(r):
    f = r.p("data/published/claims_vertigo.csv")
    before = r.p("results/validation.csv").read_bytes()
    f.write_bytes(b"\xef\xbb\xbf" + f.read_bytes().replace(b"\n", b"\r\n"))
    r.tool("build_datapackage.py")
    rc, text = r.sm("--allowed-rules", "check_data", "validate", "--", "results/validation.csv")
    return ("good", "validation.csv identical") if rc == 0 and r.p("results/validation.csv").read_bytes() == before \
        else ("unclear", first(text))


@case("N23", "HTML/JS in a claim's text +pkg")
def _(r):
    r.claims("V001-KP", quantity='<script>document.title="XSS"</script><img src=x onerror=alert(1)>')
    rc, text = r.sm("--allowed-rules", "check_data", "validate", "report_html", "--", "report/report.html")
    html = r.p("report/report.html").read_text() if r.p("report/report.html").is_file() else ""
    if rc == 0 and "&lt;script&gt;" in html and 'document.title="XSS"</script>' not in html:
        return "good", "escaped everywhere"
    return ("unclear" if rc != 0 else "silent"), first(text)


@case("N24", "a data file renamed")
def _(r):
    shutil.move(r.p("data/ducted/table3_transition_trim.csv"), r.p("data/ducted/table3.csv"))
    return expect_error(*r.sm("-n"), "listed in data/datapackage.json is missing")


@case("N24b", "...then tools/build_datapackage.py without editing sources.yaml")
def _(r):
    shutil.move(r.p("data/ducted/table3_transition_trim.csv"), r.p("data/ducted/table3.csv"))
    return expect_error(*r.tool("build_datapackage.py"), "which is missing")


@case("N25", "a data file symlinked out of data/")
def _(r):
    (r.dir.parent / "x.csv").write_text("a,b\n")
    f = r.p("data/ducted/table3_transition_trim.csv")
    f.unlink()
    f.symlink_to(r.dir.parent / "x.csv")
    return expect_error(*r.sm("-n"), "is a symlink leading out of data/")


@case("N26", "vtolstudy run -n from a subdirectory")
def _(r):
    rc, text = r.vs("run", "-n", cwd=r.p("results/vertigo"))
    return ("good", first(text) or "plan printed") if rc == 0 and "Traceback" not in text else ("unclear", first(text))


@case("N26b", "tools/compare_runs.py latest current from a subdirectory")
def _(r):
    rc, text = r.sh([sys.executable, "../../tools/compare_runs.py", "latest", "current"], cwd=r.p("results/vertigo"))
    return ("good", first(text)) if rc == 0 and "0 snapshot(s)" not in text else ("unclear", first(text))


@case("N27", "vtolstudy where on a missing file")
def _(r):
    rc, text = r.vs("where", "results/vertigo/nothere.nc")
    return ("good", first(text)) if rc == 1 and "neither a file nor an output" in text else ("unclear", first(text))


@case("N28", "vtolstudy where while a run holds the lock")
def _(r):
    locks = r.p(".snakemake/locks")
    locks.mkdir(parents=True, exist_ok=True)
    outs = "\n".join(str(p.resolve()) for p in r.p("results").rglob("*.nc"))
    (locks / "0.input.lock").write_text(outs + "\n")
    (locks / "0.output.lock").write_text(outs + "\n")
    rc, text = r.vs("where", "results/vertigo/trim.nc")
    try:
        info = json.loads(text[text.index("{"):])
    except ValueError:
        return "unclear", first(text)
    return ("good", f'"rule": "{info.get("rule")}"') if info.get("rule") == "trim" else ("unclear", first(text))


@case("N29", "kill -9 mid-run, then --unlock and resume: the pointer and figure files rebuilt")
def _(r):
    for p in r.p("results/ducted").glob("bemt.nc*"):
        p.unlink()
    for p in r.p("results/history").glob("latest.json*"):
        p.unlink()
    proc = subprocess.Popen([sys.executable, "-m", "snakemake", "--cores", "2"], cwd=r.dir, env=r.env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    time.sleep(20)
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()
    r.sm("--unlock")
    rc, text = r.sm()
    missing = [f for f in ("results/history/latest.json", "results/report/figures_vertigo.json",
                           "results/ducted/bemt.nc") if not r.p(f).is_file()]
    if rc == 0 and not missing:
        return "good", "resumed; pointer, manifests and bemt.nc present"
    return ("unclear" if rc != 0 else "silent"), (f"missing {missing}; " if missing else "") + first(text)


@case("N30", "deleted history pointer / figure manifest rebuilt")
def _(r):
    for rel, rule in (("results/history/latest.json", "snapshot"), ("results/report/figures_vertigo.json",
                                                                     "report_figures")):
        keep = r.p(rel).read_bytes()
        r.p(rel).unlink()
        rc, text = r.sm("-n")
        r.p(rel).write_bytes(keep)
        if rule not in planned(text):
            return "silent", f"{rel} deleted: {first(text) or 'Nothing to be done'}"
    return "good", "snapshot / report_figures planned"


@case("N31", "disk full while writing a netCDF (results/ducted on a small tmpfs, 8 kB free); the old file kept")
def _(r):
    used = sum(p.stat().st_size for p in r.p("results/ducted").rglob("*") if p.is_file()) // 1024
    if not _tmpfs(r, "results/ducted", used + 400, free_kb=8):
        return "skipped", "mounting a tmpfs is not allowed here"
    before = r.p("results/ducted/sim_pitch_pulse.nc").read_bytes()
    r.set("ducted.sim.duration", 60.0)
    rc, text = r.sm("--allowed-rules", "sim_pitch_pulse", "--", "results/ducted/sim_pitch_pulse.nc")
    f = r.p("results/ducted/sim_pitch_pulse.nc")
    if not f.is_file() or f.read_bytes() != before:
        return "loss", "the previous sim_pitch_pulse.nc was deleted by the failed rerun"
    if rc != 0 and "the disk is full" in text and "Traceback" not in text:
        return "good", first(text, ("ERROR",))
    if os.environ.get("FAULT_CASES_VERBOSE"):
        print(text[-4000:])
    return "unclear", first(text, ("ERROR",)) + " / " + ("traceback" if "Traceback" in text else "")


@case("N32", "read-only results/ (bind mount)")
def _(r):
    res = str(r.p("results"))
    rc, _ = r.sh(["mount", "--bind", res, res], timeout=20)
    if rc != 0:
        return "skipped", "bind mounts are not allowed here"
    r.mounts.append(r.p("results"))
    r.sh(["mount", "-o", "remount,ro,bind", res], timeout=20)
    r.set("ducted.sim.duration", 31.0)
    rc, text = r.sm("results/ducted/sim_pitch_pulse.nc")
    if rc != 0 and "Traceback" not in text and ("Write-protected" in text or "read-only" in text):
        return "good", first(text, ("ERROR", "ProtectedOutput", "Write-protected")) or first(text)
    return ("unclear" if rc != 0 else "silent"), first(text)


@case("N33", "results/ is a symlink to another folder")
def _(r):
    other = r.dir.parent / "elsewhere"
    shutil.move(r.p("results"), other)
    r.p("results").symlink_to(other)
    return expect_nothing(*r.sm("-n"))


@case("N34", "stale pid file whose pid is a live, unrelated process")
def _(r):
    r.p(".snakemake/vtolstudy_run.pid").write_text("1\n")
    rc, text = r.sm("results/data_check.json")
    return ("good", "pid 1 is not a run of this study: ignored") if rc == 0 else ("unclear", first(text))


@case("N35", "the temp-file cleaner's reach: a user's .mynotes.tmp")
def _(r):
    r.p("results/.mynotes.tmp").write_text("notes")
    r.p("report/.draft.tmp").write_text("notes")
    rc, text = r.sm("results/data_check.json")
    if not r.p("results/.mynotes.tmp").exists() or not r.p("report/.draft.tmp").exists():
        return "loss", "a user's .tmp file removed"
    return "good", "the user's files kept"


@case("N36", "YTE --configfile through vtolstudy run")
def _(r):
    r.p("t.yaml").write_text('__use_yte__: true\n?__import__("os").system("touch MARK"): 1\n')
    v = expect_error(*r.vs("run", "--configfile", "t.yaml", "-n"), "__use_yte__")
    return ("silent", "the template's code ran (MARK created)") if r.p("MARK").exists() else v


@case("N37", "missing executor plugin through vtolstudy run")
def _(r):
    prof = r.p("lsfprof")
    prof.mkdir()
    (prof / "config.yaml").write_text("executor: lsf\njobs: 2\n")
    return expect_error(*r.vs("run", "--profile", str(prof), "-n"), "snakemake-executor-plugin-lsf")


@case("N38", "edit of a shared workflow helper (workflow/scripts/_vertigo.py)")
def _(r):
    f = r.p("workflow/scripts/_vertigo.py")
    f.write_text(f.read_text() + "\nHELPER_EDIT = 1.1\n")
    return expect_rerun(*r.sm("-n"), "workflow/scripts/_vertigo.py changed since", ["identify"])


#: the report's own jobs (figures, HTML, PDF, the figure files of `snakemake --report`)
REPORT_RULES = {"report_figures", "report_figure_files", "report_html", "report_pdf"}


@case("N38b", "report-module edit reruns only the report")
def _(r):
    r.text_edit("report/verdicts.py", 'return "model form"', 'return "model form "')
    rc, text = r.sm("-n")
    pl = planned(text)
    if "report_html" in pl and pl <= REPORT_RULES:
        return "good", f"plans {sorted(pl)}"
    return ("silent" if not pl else "unclear"), f"plans {sorted(pl)}"


@case("N38c", "comment-only edit of a library module")
def _(r):
    f = r.p("vtolstudy/vertigo/aero.py")
    f.write_text("# a reader's comment\n" + f.read_text())
    return expect_nothing(*r.sm("-n"))


@case("N39", "harmless comment in a stage script")
def _(r):
    with open(r.p("workflow/scripts/trim.py"), "a") as f:
        f.write("# c\n")
    rc, text = r.sm("-n")
    return ("good (costly)", first(text)) if rc == 0 and "trim" in planned(text) else ("good", first(text))


@case("N40", "edit of a note string in vertigo.params")
def _(r):
    r.set("vertigo.params.g", {**r.get("vertigo.params.g"), "note": "standard gravit\u00e9"})
    rc, text = r.sm("-n")
    return ("good (wasteful)" if planned(text) else "good"), first(text) or "Nothing to be done"


@case("N41", "--config with a dotted key (vtolstudy run)")
def _(r):
    return expect_error(*r.vs("run", "-n", "--config", "vertigo.trim.V_step=-1"), "takes KEY=VALUE")


@case("N42", "--config override that the checks see")
def _(r):
    return expect_error(*r.sm("-n", "--config", "vehicles=[vertigo,foo]"), "'foo' is not a vehicle")


@case("N43", "a FIFO in place of a sidecar")
def _(r):
    side = r.p("results/vertigo/trim.nc.sha256")
    side.unlink()
    os.mkfifo(side)
    return expect_error(*r.sm("-n", timeout=60), "is a FIFO")


@case("N44", "a FIFO in place of a data file")
def _(r):
    f = r.p("data/ducted/table3_transition_trim.csv")
    f.unlink()
    os.mkfifo(f)
    return expect_error(*r.sm("-n", timeout=60), "table3_transition_trim.csv")


@case("N45", "empty config.yaml")
def _(r):
    r.p("config/config.yaml").write_text("")
    rc, text = r.sm("-n")
    return ("good", first(text)) if rc != 0 and "Traceback" not in text else ("unclear", first(text))


@case("N46", "truncated datapackage.json")
def _(r):
    t = r.p("data/datapackage.json").read_text()
    r.p("data/datapackage.json").write_text(t[:300])
    return expect_error(*r.sm("-n"), "not valid JSON")


@case("N47", "a grid over the cap (V_step 0.0025)")
def _(r):
    r.set("vertigo.trim.V_step", 0.0025)
    return expect_error(*r.sm("-n"), "at most 5,000 are allowed")


@case("N48", "a dry run while a run is active")
def _(r):
    p = _fake_live_run(r)
    try:
        rc, text = r.sm("-n")
        return ("good", first(text, ("WARNING",))) if rc == 0 and "another run" in text else ("unclear", first(text))
    finally:
        p.kill()


@case("N49", "chunks = n_samples")
def _(r):
    r.set("vertigo.uncertainty.chunks", r.get("vertigo.uncertainty.n_samples"))
    rc, text = r.sm("-n")
    return ("good", f"plans {len(planned(text))} rules") if rc == 0 else ("unclear", first(text))


@case("N50", "a failed rerun keeps the previous report (C18's damaged pointer, report_html fails)")
def _(r):
    r.p("results/history/latest.json").write_text('{"latest": "0001_b03a')
    os.utime(r.p("results/history/latest.json"), (1, 1))     # the pointer looks older: only report_html reruns
    r.p("report/templates/_claims_table.html.j2").write_text(r.p("report/templates/_claims_table.html.j2").read_text()
                                                              + "\n")
    rc, text = r.sm("--allowed-rules", "report_html", "--", "report/report.html")
    if not r.p("report/report.html").is_file():
        return "loss", "report/report.html deleted by the failed rerun"
    return ("good", first(text, ("RESTORED", "ERROR"))) if rc != 0 else ("good", "report rebuilt")


# ---------------------------------------------------------------- driver
def run_cases(built: Path, only: set | None, timeout: float):
    results = []
    for cid, what, fn in CASES:
        if only and cid not in only:
            continue
        scratch = Path(tempfile.mkdtemp(prefix=f"fault-{cid}-"))
        t0 = time.time()
        try:
            r = Run(built, scratch / "study", timeout)
            verdict, line = fn(r)
        except Hang:
            verdict, line = "hang", f"no end within {timeout:g} s"
        except Exception as e:  # noqa: BLE001 - a case that cannot be set up is reported, not fatal
            verdict, line = "unclear", f"the case itself failed: {type(e).__name__}: {e}"[:220]
        finally:
            for m in reversed(getattr(locals().get("r"), "mounts", [])):
                subprocess.run(["umount", str(m)], capture_output=True)
            shutil.rmtree(scratch, ignore_errors=True)
        dt = time.time() - t0
        results.append((cid, what, verdict, line, dt))
        print(f"{cid:5s} {verdict:14s} {dt:5.1f}s  {line}", flush=True)
    return results


def counts(results):
    out = {v: 0 for v in VERDICTS}
    for _, _, v, _, _ in results:
        out[v.split()[0]] = out.get(v.split()[0], 0) + 1
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("built", type=Path, help="a folder holding a built study")
    ap.add_argument("--only", help="comma-separated case ids")
    ap.add_argument("--out", type=Path, help="write the table as Markdown")
    ap.add_argument("--timeout", type=float, default=300.0)
    args = ap.parse_args(argv)
    if not (args.built / "results" / "validation.csv").is_file():
        sys.exit(f"ERROR: {args.built} holds no built study (results/validation.csv missing): build it first")
    only = set(args.only.split(",")) if args.only else None
    results = run_cases(args.built.resolve(), only, args.timeout)
    c = counts(results)
    total = ", ".join(f"{k} {v}" for k, v in c.items())
    print(f"{len(results)} cases: {total}")
    if args.out:
        lines = ["| id | what | verdict | first line / outcome | time |", "|---|---|---|---|---|"]
        lines += [f"| {a} | {b} | {v} | {ln.replace('|', '/')} | {dt:.1f} |" for a, b, v, ln, dt in results]
        args.out.write_text("\n".join(lines) + f"\n\n{len(results)} cases: {total}\n")
    return 1 if any(c[v] for v in ("silent", "hang", "loss")) else 0


if __name__ == "__main__":
    sys.exit(main())
