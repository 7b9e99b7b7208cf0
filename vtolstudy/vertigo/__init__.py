"""The Vertigo tail-sitter mini-UAV (paper 001, seed ``001_bd6a073d72f04a84.txt``).

Modules: ``aero`` (Polhamus/linear lift, drag polar, Lamar pitching moment, elevon),
``calibrate`` (coefficient sets, the external-wing fit, the Lamar chord), ``propeller``
(McCormick's propeller at incidence, induced velocity), ``trim`` (the 10-equation longitudinal
equilibrium and its sweep), ``params`` (model objects assembled from config values and artifacts),
``identify`` (k_N, eta, I_y and C_mq), ``dynamics`` (the 5-state nonlinear model and its
linearisation), ``schedule_check`` (nonlinear frozen-point check of the gain schedule),
``simulate`` (the closed-loop transition) and ``extract`` (the claim extractors).

May import: ``vtolstudy.linear``, ``vtolstudy.claims``. Never ``vtolstudy.ducted``.
"""
