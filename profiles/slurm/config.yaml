# Slurm cluster profile (snakemake-executor-plugin-slurm):
#   pip install snakemake-executor-plugin-slurm
#   snakemake --profile profiles/slurm
# Every rule declares threads and resources (mem_mb, runtime in minutes); Slurm jobs get them.
# Edit the account and partition for your cluster. Provenance needs no git inside a job: the commit
# is resolved once when the workflow is parsed on the submit host and passed to every job in the
# environment variable VTOLSTUDY_GIT_COMMIT (Slurm exports the submit environment by default).
executor: slurm
jobs: 50
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: true
default-resources:
  slurm_account: "your_account"
  slurm_partition: "your_partition"
  mem_mb: 2000
  runtime: 30
