# Default Snakemake profile (Snakemake loads workflow/profiles/default automatically).
# Command-line flags override it; `--workflow-profile none` switches it off.
cores: 2
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
