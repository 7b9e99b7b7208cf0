# Software environment of every rule (snakemake --sdm conda). The library itself is installed
# from the repository (pip install -e .), so the rules' scripts import the same vtolstudy.
name: vtolstudy
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy>=1.26
  - scipy>=1.11
  - pandas>=2.0
  - xarray>=2024.1
  - netcdf4>=1.6
  - matplotlib>=3.8
  - jinja2>=3.1
  - python-control>=0.10
  - frictionless>=5.0
  - weasyprint=70.0
  - pyyaml>=6
  - jsonschema>=4
  - salib>=1.4.8
  - casadi>=3.6
  - slycot>=0.6
  - pip
  - pip:
      - --editable ../..
