# snapshot: record the completed run under results/history/<sequence>_<config sha12>/ (a new
# folder only when the config or the results changed) and point results/history/latest.json at
# the newest two snapshots, which the report compares ("Since the previous run").
HISTORY_DIR = "results/history"
HISTORY_POINTER = f"{HISTORY_DIR}/latest.json"
RUN_COMMIT = __import__("os").environ.get("VTOLSTUDY_GIT_COMMIT", "unknown")  # resolved once at parse time (common.smk)
# the report section "Since the previous run" (report/build.py SECTIONS, report/history.py) reads the pointer
globals().setdefault("REPORT_SECTION_INPUTS", {})["history"] = {
    "pointer": HISTORY_POINTER,
    "code": "report/history.py",
    "template": "report/templates/_history.html.j2",
}


rule snapshot:
    input:
        validation="results/validation.csv",
        data_check="results/data_check.json",
        artifacts=report_artifacts(),
        variants=lambda w: history_variant_inputs(),
        uq=lambda w: uq_targets(),  # the uncertainty stage is part of every snapshot (issue 22)
        sections=lambda w: [f for f in section_inputs() if f.endswith(".nc")],  # beyond the paper (issue 30)
        code="report/history.py",
    output:
        HISTORY_POINTER,
        f"{HISTORY_POINTER}.sha256",
    log:
        "logs/snapshot.log",
    benchmark:
        "benchmarks/out/snapshot.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        config=lambda w: config,
        commit=RUN_COMMIT,
        history=lambda w: HISTORY_DIR,
    script:
        "../scripts/snapshot.py"
