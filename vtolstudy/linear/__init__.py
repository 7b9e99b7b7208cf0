"""The linear-systems toolkit: what works on any linear vehicle ``x' = A x + B u``.

Modules: ``modes`` (eigenvalues, damping tables, dominant states, modal analysis over a sweep),
``tracking`` (continuous mode branches across a sweep), ``lqr`` (weights, LQR gains and closed
loops over a sweep; the only module that imports python-control), ``schedule`` (gain schedules
and frozen-point checks), ``vehicle`` (vehicles given as stability-derivative tables or A, B
matrices).

May import: ``vtolstudy.claims`` only. Never a vehicle package (``vertigo``, ``ducted``).
This ``__init__`` imports nothing, so ``import vtolstudy.linear.modes`` does not load control.
"""
