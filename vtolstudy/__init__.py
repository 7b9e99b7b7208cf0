"""vtolstudy: pure-function models for reproducing two VTOL flight-dynamics studies.

Packages (the allowed import arrows are checked by tests/test_import_rules.py):

- ``vtolstudy.vertigo``: the Vertigo tail-sitter (paper 001) and its claim extractors;
- ``vtolstudy.ducted``: the ducted-fan VTOL drone (paper 000) and its claim extractors;
- ``vtolstudy.linear``: the linear-systems toolkit for any vehicle (modes, tracking, LQR,
  gain schedules, vehicles given as derivatives or matrices);
- ``vtolstudy.claims``: the published-claims table, extractor helpers, the join and the verdicts,
  artifact provenance.

A vehicle package may import ``linear`` and ``claims``; ``linear`` and ``claims`` import no vehicle;
no vehicle imports another; nothing in vtolstudy imports ``workflow/`` or ``report/``.
Modules know physics and numerics only: no file paths, no Snakemake, no printing.
"""

__version__ = "0.1.0"
