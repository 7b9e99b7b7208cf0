# Slurm cluster profile (snakemake-executor-plugin-slurm):
#   pip install -c requirements.lock -e ".[slurm]"
#   export VTOLSTUDY_SLURM_ACCOUNT=<your account>
#   snakemake --profile profiles/slurm
# Every rule declares threads and resources (mem_mb, runtime in minutes); Slurm jobs get them.
# The account is read from VTOLSTUDY_SLURM_ACCOUNT (the workflow stops with a message when it is unset);
# the cluster's default partition is used unless you add slurm_partition below or pass
# --default-resources slurm_partition=<name>. Provenance needs no git inside a job: the commit
# is resolved once when the workflow is parsed on the submit host and passed to every job in the
# environment variable VTOLSTUDY_GIT_COMMIT (Slurm exports the submit environment by default).
executor: slurm
jobs: 50
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: true
default-resources:
  slurm_account: "'$VTOLSTUDY_SLURM_ACCOUNT'"
  mem_mb: 2000
  runtime: 30
