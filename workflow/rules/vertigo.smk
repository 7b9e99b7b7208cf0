# The Vertigo tail-sitter chain (paper 001), one job per stage for the default and every model variant
# (issue 27): calibrate -> identify_propulsion -> trim, tunnel -> identify -> linearize -> (modes, lqr:
# modes.smk) -> simulate, schedule_check.
# Each rule writes every variant's artifact of its stage at the path it always had:
# results/vertigo/<stage>.nc for the default and results/vertigo/variants/<name>/<stage>.nc for a
# variant of vertigo.variants whose overrides change the stage or anything upstream of it (today's
# reuse rule, vtolstudy.configcheck.chain.artifact: nothing is computed twice, an untouched variant
# reads the default's). The rule's one param `batch` (common.smk chain_batch) lists, per artifact, the
# variant's stage slice (chain.stage_params) and the files it reads; workflow/scripts/_batch.py runs
# the stage's body once per item and writes each artifact's sidecar with ITS params and input hashes.
# Adding a variant adds outputs to these jobs, never a job.

VERTIGO_CLAIMS = "data/published/claims_vertigo.csv"


rule calibrate:
    input:
        chain_inputs("calibrate"),
    output:
        chain_outputs("calibrate"),
    log:
        "logs/vertigo/calibrate.log",
    benchmark:
        "benchmarks/out/vertigo/calibrate.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        batch=chain_params("calibrate"),
    script:
        "../scripts/calibrate.py"


rule identify_propulsion:
    input:
        chain_inputs("identify_propulsion"),
    output:
        chain_outputs("identify_propulsion"),
    log:
        "logs/vertigo/identify_propulsion.log",
    benchmark:
        "benchmarks/out/vertigo/identify_propulsion.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        batch=chain_params("identify_propulsion"),
    script:
        "../scripts/identify_propulsion.py"


rule trim:
    input:
        chain_inputs("trim"),
    output:
        chain_outputs("trim"),
    log:
        "logs/vertigo/trim.log",
    benchmark:
        "benchmarks/out/vertigo/trim.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        batch=chain_params("trim"),
    script:
        "../scripts/trim.py"


rule tunnel:
    input:
        chain_inputs("tunnel"),
    output:
        chain_outputs("tunnel"),
    log:
        "logs/vertigo/tunnel.log",
    benchmark:
        "benchmarks/out/vertigo/tunnel.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        batch=chain_params("tunnel"),
    script:
        "../scripts/tunnel.py"


rule identify:
    input:
        chain_inputs("identify"),
    output:
        chain_outputs("identify"),
    log:
        "logs/vertigo/identify.log",
    benchmark:
        "benchmarks/out/vertigo/identify.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        batch=chain_params("identify"),
    script:
        "../scripts/identify.py"


rule linearize:
    input:
        chain_inputs("linearize"),
    output:
        chain_outputs("linearize"),
    log:
        "logs/vertigo/linearize.log",
    benchmark:
        "benchmarks/out/vertigo/linearize.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        batch=chain_params("linearize"),
    script:
        "../scripts/linearize.py"


rule simulate:
    input:
        chain_inputs("simulate"),
    output:
        chain_outputs("simulate"),
    log:
        "logs/vertigo/simulate.log",
    benchmark:
        "benchmarks/out/vertigo/simulate.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        batch=chain_params("simulate"),
    script:
        "../scripts/simulate.py"


rule schedule_check:
    input:
        chain_inputs("schedule_check"),
    output:
        chain_outputs("schedule_check"),
    log:
        "logs/vertigo/schedule_check.log",
    benchmark:
        "benchmarks/out/vertigo/schedule_check.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        batch=chain_params("schedule_check"),
    script:
        "../scripts/schedule_check.py"
