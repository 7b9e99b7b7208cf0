# Issue 23 (ecosystem): checks of the execution environment; Snakemake's view of the integrity sidecars.
import os as _os


def check_slurm_account():
    """With the Slurm executor, the account comes from VTOLSTUDY_SLURM_ACCOUNT (profiles/slurm/config.yaml):
    stop with one line when it is unset, before any job is submitted with a bogus account."""
    plugin = getattr(workflow, "executor_plugin", None)
    if getattr(plugin, "name", None) == "slurm" and not _os.environ.get("VTOLSTUDY_SLURM_ACCOUNT"):
        raise WorkflowError(
            "the Slurm profile takes the account from the environment variable VTOLSTUDY_SLURM_ACCOUNT, "
            "which is unset: export VTOLSTUDY_SLURM_ACCOUNT=<your account>"
        )


def report_figure_dirs():
    """The report's figures as PNG files (results/report/figures/<vehicle>/), for `snakemake --report`."""
    return [f"results/report/figures/{v}" for v in report_vehicles()]


onstart:
    # the executor is known once the run starts (not while the Snakefile is parsed); a dry run submits nothing
    check_slurm_account()


# Jobs of about a second of CPU (Python start-up and a little I/O: benchmarks/out/, cpu_time 0.8-2 s) run on
# the submitting host under a cluster executor instead of waiting in the queue: the data check, the gathers,
# the tables and the run record. `all` and `verify` do no work of their own.
localrules:
    all,
    check_data,
    verify,
    uq_gather,
    validate,
    snapshot,
    report_figure_files,
