"""The quiet terminal (issue 30, item 6): one line per job with the progress count, errors and warnings in
full, Snakemake's chatter dropped; nothing is installed with VTOLSTUDY_LOG=full or when the user asked for
Snakemake's own detail.  Records built as Snakemake 9 logs them (``extra=dict(event=LogEvent...)``)."""
import importlib.util
import logging
import subprocess
import sys
from pathlib import Path

from snakemake_interface_logger_plugins.common import LogEvent

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("_quiet", ROOT / "workflow/scripts/_quiet.py")
Q = importlib.util.module_from_spec(spec)
spec.loader.exec_module(Q)


def rec(msg="", level=logging.INFO, **extra):
    r = logging.LogRecord("snakemake", level, __file__, 1, msg, None, None)
    r.__dict__.update(extra)
    return r


def lines(records):
    f = Q.QuietTerminal()
    fmt = Q.QuietFormatter(logging.Formatter("%(message)s"))
    return [fmt.format(r) for r in records if f.filter(r)]


def test_one_line_per_job_with_progress_count():
    out = lines([
        rec("Building DAG of jobs..."), rec("Job stats:\njob count\n..."), rec("Select jobs to execute..."),
        rec("", event=LogEvent.JOB_INFO, jobid=3, rule_name="trim",
            output=["results/vertigo/trim.nc", "results/vertigo/trim.nc.sha256"]),
        rec("Execute 1 jobs..."), rec("Finished jobid: 3 (Rule: trim)", event=LogEvent.JOB_FINISHED, job_id=3),
        rec("", event=LogEvent.PROGRESS, done=7, total=110),
        rec("Shell command: None", event=LogEvent.SHELLCMD),
        rec("PROVENANCE: results/vertigo/trim.nc was made with ...", level=logging.WARNING),
        rec("Finished jobid: 9 (Rule: all)", event=LogEvent.JOB_FINISHED, job_id=9),
        rec("", event=LogEvent.PROGRESS, done=110, total=110),
        rec("Complete log(s): /x/.snakemake/log/a.log"),
    ])
    assert out == ["[  7/110] trim  results/vertigo/trim.nc",
                   "PROVENANCE: results/vertigo/trim.nc was made with ...",
                   "[110/110] all", "Complete log(s): /x/.snakemake/log/a.log"]


def test_errors_kept_in_full():
    err = rec("Error in rule bad", level=logging.ERROR, event=LogEvent.JOB_ERROR)
    assert lines([err, rec("Exiting because a job execution failed.", level=logging.ERROR)]) == [
        "Error in rule bad", "Exiting because a job execution failed."]


class _Handler(logging.Handler):
    def __init__(self, **settings):
        super().__init__()
        self.name = "DefaultStreamHandler"
        f = logging.Filter()
        f.__dict__.update({"verbose": False, "printshellcmds": False, "dryrun": False, **settings})
        self.addFilter(f)
        self.setFormatter(logging.Formatter())

    def emit(self, record):
        pass


def test_install_only_on_the_terminal_and_not_when_detail_is_asked():
    log = logging.getLogger("quiet-test")
    log.handlers = [_Handler(), _Handler(printshellcmds=True)]
    file_h = logging.FileHandler("/dev/null")
    log.addHandler(file_h)
    assert Q.install(log, environ={})
    assert any(isinstance(f, Q.QuietTerminal) for f in log.handlers[0].filters)
    assert not any(isinstance(f, Q.QuietTerminal) for f in log.handlers[1].filters)   # --printshellcmds
    assert not any(isinstance(f, Q.QuietTerminal) for f in file_h.filters)           # the complete log
    log.handlers = [_Handler()]
    assert not Q.install(log, environ={"VTOLSTUDY_LOG": "full"})


def test_default_profile_prints_no_shell_commands():
    text = (ROOT / "profiles/default/config.yaml").read_text()
    import yaml
    assert not yaml.safe_load(text).get("printshellcmds", False)


def test_real_snakemake_run_is_quiet(tmp_path):
    """A two-job workflow run by the real Snakemake with the filter installed: one line per job."""
    (tmp_path / "Snakefile").write_text(
        f"import importlib.util\nspec = importlib.util.spec_from_file_location('_quiet', {str(ROOT / 'workflow/scripts/_quiet.py')!r})\n"
        "Q = importlib.util.module_from_spec(spec); spec.loader.exec_module(Q); Q.install()\n"
        "rule all:\n    input: 'b.txt'\nrule a:\n    output: 'a.txt'\n    shell: 'echo a > {output}'\n"
        "rule b:\n    input: 'a.txt'\n    output: 'b.txt'\n    shell: 'cp {input} {output}'\n")
    res = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    out = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert out[:3] == ["[1/3] a  a.txt", "[2/3] b  b.txt", "[3/3] all"], out
    assert out[-1].startswith("Complete log(s):") and len(out) == 4
