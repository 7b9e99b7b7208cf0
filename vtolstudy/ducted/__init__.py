"""The ducted-fan fixed-wing VTOL drone (paper 000, seed ``000_27c1057f1b7fbc65.txt``).

Modules: ``bemt`` (characteristic-station BEMT of the lift fan and thrust duct), ``hover``
(hover balance, identification of the mass and arm ratio), ``linear`` (control derivatives of
the hover linear model), ``audit`` (checks of the paper's own tables and printed forms),
``pitch_pulse`` (the tethered 2 deg pitch-pulse response) and ``extract`` (the claim extractors).

May import: ``vtolstudy.linear``, ``vtolstudy.claims``. Never ``vtolstudy.vertigo``.
"""
