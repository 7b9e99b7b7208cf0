# Default Snakemake profile: Snakemake 9 loads profiles/default/ beside the Snakefile (or in the
# working directory) automatically. Command-line flags override it; `--workflow-profile none` switches it off.
cores: 2
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
