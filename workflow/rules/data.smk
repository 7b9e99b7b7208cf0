# check_data: verify every input of data/datapackage.json (Table Schema and sha256).


rule check_data:
    input:
        package="data/datapackage.json",
        files=datapackage_files(),
    output:
        "results/data_check.json",
    log:
        "logs/check_data.log",
    benchmark:
        "benchmarks/out/check_data.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/check_data.py"
