"""vtolstudy: pure-function models for reproducing two VTOL flight-dynamics studies.

Modules know physics and numerics only: no file paths, no Snakemake, no printing.
"""

__version__ = "0.1.0"
