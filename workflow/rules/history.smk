# snapshot: record the completed run under results/history/<sequence>_<config sha12>/ (a new
# folder only when the config or the results changed) and point results/history/latest.json at
# the newest two snapshots, which the report compares ("Since the previous run").
import subprocess as _subprocess


def _commit_at_parse_time():
    """git HEAD (+dirty) of the working directory, resolved once when the workflow is parsed;
    "unknown" outside a git checkout or without git (jobs never call git for it)."""
    try:
        head = _subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True,
                               timeout=10).stdout.strip()
        dirty = _subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                                text=True, timeout=10).stdout.strip()
        return head + ("+dirty" if dirty else "") if head else "unknown"
    except Exception:
        return "unknown"


#: every artifact of a variant's chain (rules variant_calibrate ... variant_simulate)
HISTORY_VARIANT_STAGES = ("aero", "propulsion", "trim", "identified", "linear", "modes", "lqr", "sim_transition")


def history_variant_inputs():
    """Artifacts of the model variants (issue 10) the snapshot records: every variant's chain and
    validation table, and the ablation table; [] when no variant is declared."""
    if "vertigo" not in config["vehicles"] or len(variant_names()) < 2:
        return []
    out = {"results/vertigo/variants/ablation.nc"}
    for v in variant_names()[1:]:
        out.update(variant_artifact(v, s) for s in HISTORY_VARIANT_STAGES)
        out.add(f"results/vertigo/variants/{v}/validation.csv")
    return sorted(out - set(report_artifacts()))


HISTORY_DIR = "results/history"
HISTORY_POINTER = f"{HISTORY_DIR}/latest.json"
RUN_COMMIT = _commit_at_parse_time()
# the report section "Since the previous run" (report/build.py SECTIONS, report/history.py) reads the pointer
globals().setdefault("REPORT_SECTION_INPUTS", {})["history"] = {
    "pointer": HISTORY_POINTER, "code": "report/history.py", "template": "report/templates/_history.html.j2"}


rule snapshot:
    input:
        validation="results/validation.csv",
        data_check="results/data_check.json",
        artifacts=report_artifacts(),
        variants=lambda w: history_variant_inputs(),
        code="report/history.py",
    output:
        HISTORY_POINTER,
    params:
        config=lambda w: config,
        commit=RUN_COMMIT,
        history=HISTORY_DIR,
    log:
        "logs/snapshot.log",
    benchmark:
        "benchmarks/out/snapshot.tsv"
    script:
        "../scripts/snapshot.py"
