"""The published claims and the verdicts: what is compared with what, and how it is judged.

Modules: ``table`` (access to the claims table, calibration targets), ``extract`` (helpers shared
by the vehicles' claim extractors), ``verdict`` (the checks of the claims and errata tables, the
join of claims with extracted values, statuses and the summary), ``provenance`` (CF and
provenance attributes of every artifact).

May import: nothing of vtolstudy outside this package.
"""
