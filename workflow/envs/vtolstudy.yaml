# Software environment of every rule (snakemake --sdm conda). Only the dependencies: the jobs import the
# vtolstudy library from the workflow's own checkout (workflow/scripts/_common.py puts the repository root
# on sys.path when vtolstudy is not installed), so the env works from any --conda-prefix and never installs
# the project by a relative path. Pinned exactly to requirements.lock's versions for Python 3.11 (conda-forge
# names; tests/test_conda_env.py keeps it equal to pyproject.toml and the lock).
name: vtolstudy
channels:
  - conda-forge
  - bioconda
  - nodefaults
dependencies:
  - python=3.11
  - snakemake==9.27.2
  - numpy==2.4.6
  - scipy==1.17.1
  - pandas==3.1.2
  - xarray==2026.9.0
  - netcdf4==1.7.6
  - matplotlib==3.11.2
  - jinja2==3.1.6
  - control==0.10.2
  - frictionless==5.21.0
  - weasyprint==70.0
  - pyyaml==6.0.5
  - pint==0.25.3
  - jsonschema==4.26.0
  - salib==1.6.0
  - cf_xarray==0.11.3
  - casadi==3.8.2
  - slycot==0.7.1
