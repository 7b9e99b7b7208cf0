"""A quiet terminal for `snakemake` (issue 30, item 6): one line per finished job with the progress count
(``[ 12/110] trim  results/vertigo/trim.nc``), warnings and errors in full, the report's path last.

Installed at parse time (workflow/rules/common.smk) on Snakemake's terminal handler only: the complete
log (every job's rule block, as Snakemake writes it) still goes to ``.snakemake/log/`` (its path is printed
at the end), and every job's own log to ``logs/``.  ``VTOLSTUDY_LOG=full`` (or Snakemake's ``--verbose``,
``--printshellcmds``, ``--dry-run``) keeps Snakemake's own terminal output.
"""
from __future__ import annotations

import logging
import os
import re

#: informational lines of Snakemake's that the terminal does without (they stay in the complete log)
DROPPED = re.compile(r"^(Select jobs to execute|Execute \d+ jobs|Assuming unrestricted shared filesystem|"
                     r"Building DAG of jobs|Using shell:|Provided cores:|Rules claiming more threads|"
                     r"Job stats:|Conda environments: ignored|Singularity containers: ignored|"
                     r"Elapsed time:|Waiting at most|Using profile)")
_FINISHED = re.compile(r"Finished jobid: (\d+) \(Rule: ([^)]+)\)")


def _event(record) -> str:
    ev = getattr(record, "event", None)
    return str(getattr(ev, "value", ev) or "")


class QuietTerminal(logging.Filter):
    """Keeps warnings and errors, the job errors, plain messages other than :data:`DROPPED`; drops job
    blocks and 'Finished jobid' lines, remembering them; turns each progress record into one line."""

    def __init__(self, formatter: logging.Formatter | None = None):
        super().__init__()
        self.jobs: dict[int, str] = {}     # jobid -> "rule  first output"
        self.finished: list[str] = []      # jobs finished since the last progress record
        self.formatter = formatter

    def job_label(self, jobid: int, rule: str) -> str:
        return self.jobs.pop(jobid, rule)

    def filter(self, record: logging.LogRecord) -> bool:
        ev = _event(record)
        if ev == "job_info":
            out = list(getattr(record, "output", None) or [])
            main = next((o for o in out if not str(o).endswith(".sha256")), out[0] if out else "")
            self.jobs[int(getattr(record, "jobid", -1))] = f"{getattr(record, 'rule_name', '?')}  {main}".rstrip()
            return False
        if ev == "job_finished":
            m = _FINISHED.search(str(record.getMessage()))
            if m:
                self.finished.append(self.job_label(int(m.group(1)), m.group(2)))
            return False
        if ev == "progress":
            done, total = int(getattr(record, "done", 0)), int(getattr(record, "total", 0))
            label = "; ".join(self.finished) or "job"
            self.finished = []
            record.vtolstudy_line = f"[{done:>{len(str(total))}}/{total}] {label}"
            return True
        if ev in ("shellcmd", "run_info", "workflow_started", "debug_dag", "group_info"):
            return record.levelno >= logging.WARNING
        if record.levelno >= logging.WARNING or ev in ("job_error", "group_error", "error"):
            return True
        return not DROPPED.match(str(record.getMessage() or "").lstrip())


class QuietFormatter(logging.Formatter):
    """Snakemake's own formatter, except for the one-line progress records of :class:`QuietTerminal`."""

    def __init__(self, inner: logging.Formatter):
        super().__init__()
        self.inner = inner

    def format(self, record):
        line = getattr(record, "vtolstudy_line", None)
        return line if line is not None else self.inner.format(record)


def install(logger: logging.Logger | None = None, environ=os.environ) -> bool:
    """Make Snakemake's terminal handler quiet (see the module docstring); True when installed."""
    if environ.get("VTOLSTUDY_LOG", "").strip().lower() == "full":
        return False
    if logger is None:
        from snakemake.logging import logger
    done = False
    for h in list(getattr(logger, "handlers", [])):
        if getattr(h, "name", "") != "DefaultStreamHandler" or any(isinstance(f, QuietTerminal) for f in h.filters):
            continue
        settings = [getattr(f, a, None) for f in h.filters for a in ("verbose", "printshellcmds", "dryrun")]
        if any(settings):
            continue      # the user asked for Snakemake's own detail
        h.addFilter(QuietTerminal())
        if h.formatter is not None:
            h.setFormatter(QuietFormatter(h.formatter))
        done = True
    return done
