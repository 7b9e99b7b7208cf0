# Snakemake workflow catalog metadata (https://snakemake.github.io/snakemake-workflow-catalog/)
usage:
  mandatory-flags:
    desc: >-
      Run from the repository root with the package installed (pip install -e .); the config is
      config/config.yaml (documented key by key in config/README.md) and the default profile
      workflow/profiles/default sets 2 cores. On a Slurm cluster use --profile profiles/slurm.
    flags: "--cores 2"
  software-stack-deployment:
    conda: true
    singularity: false
    singularity+conda: false
  report: false
