# Default Snakemake profile: Snakemake 9 loads profiles/default/ beside the Snakefile (or in the
# working directory) automatically. Command-line flags override it; `--workflow-profile none` switches it off.
# No printshellcmds: every rule runs a script, so it printed "Shell command: None" once per job (issue 30);
# the terminal shows one line per job (workflow/scripts/_quiet.py), the complete log is in .snakemake/log/.
cores: 2
rerun-incomplete: true
show-failed-logs: true
