"""uq_sobol: Sobol first-order and total indices of the headline outputs -> results/vertigo/uq/sobol.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _uq  # noqa: E402
import numpy as np  # noqa: E402

from vtolstudy.vertigo.extract import EXTRACTORS  # noqa: E402
from vtolstudy.vertigo.propagate import propagate  # noqa: E402
from vtolstudy.vertigo.sensitivity import design, indices, sobol_dataset  # noqa: E402
from vtolstudy.vertigo.uq_claims import HEADLINE, sample_claims  # noqa: E402

UNITS = {"V001-REG-ALPHA13": "degree", "V001-AW-MAX": "degree", "V001-AW-MAX-ALPHA": "degree",
         "V001-DM-MAX": "degree", "V001-P-MIN": "W", "V001-P-MIN-V": "m s-1", "cl_worst_real": "rad s-1"}
BATCH = 1024  # model runs per propagation call (memory bound)


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    S = P.uncertainty["sobol"]
    try:
        groups, nominal, grid, Q, R = _uq.load(snakemake.input, P)
        _, values = design(groups, S["base_samples"], P.uncertainty["seed"])
    except ValueError as exc:
        _common.fail(str(exc))
    runs = next(iter(values.values())).size
    log.info("Saltelli design: %d base samples x (%d factors + 2) = %d runs", S["base_samples"], len(groups), runs)
    Y = np.full((runs, len(HEADLINE)), np.nan)
    for a in range(0, runs, BATCH):
        part = {k: v[a:a + BATCH] for k, v in values.items()}
        ds = propagate(part, nominal, grid, Q, R, P.lift_law, P.trim["tol"])
        Y[a:a + BATCH] = sample_claims(ds, EXTRACTORS, HEADLINE)
    res = indices(groups, Y, S["bootstrap"], S["conf_level"], seed=P.uncertainty["seed"])
    out = sobol_dataset(groups, HEADLINE, Y, res, S["base_samples"], S["bootstrap"], S["conf_level"],
                        units=[UNITS.get(h, "rad s-1") for h in HEADLINE])
    for h, s1, st in zip(HEADLINE, res["S1"], res["ST"]):
        if np.all(np.isfinite(st)):
            top = np.argsort(-st)[:3]
            log.info("%s: largest total indices %s", h, ", ".join(f"{groups[k].label} {st[k]:.2f}" for k in top))
        else:
            log.warning("%s: no indices (a run without a value)", h)
    cfg = {"uncertainty": P.uncertainty, "params": P.params, "lift_law": P.lift_law,
           "coefficient_set": P.coefficient_set, "trim": P.trim, "lqr": P.lqr}
    _common.write_nc(out, snakemake.output[0], _common.provenance(snakemake, "Vertigo Sobol indices", "vertigo", cfg))


main(snakemake)  # noqa: F821
