"""trim_alt: the equilibrium sweep with the other lift law (for comparison) -> results/vertigo/trim_alt.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _vertigo  # noqa: E402

from vtolstudy.vertigo.trim import speed_grid, sweep, sweep_dataset  # noqa: E402

OTHER = {"linear": "polhamus", "polhamus": "linear"}


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    trim = P.trim

    class Alt:  # the rule's params with the other lift law
        params, coefficient_set, lift_law = P.params, P.coefficient_set, OTHER[P.lift_law]

    try:
        p, coef, _ = _vertigo.load_model(snakemake.input, Alt)
        points = sweep(speed_grid(trim["V_start"], trim["V_stop"], trim["V_step"]), p, coef, trim["tol"], trim["max_iter"])
    except ValueError as exc:
        _common.fail(str(exc))
    ds = sweep_dataset(points, p, coef)
    ds.attrs.update({"coefficient_set": P.coefficient_set, "compared_with_lift_law": P.lift_law,
                     "note": "same identified k_N and eta as the main sweep; only the lift law differs"})
    log.info("%s lift law: %d of %d points converged", Alt.lift_law, int(ds["converged"].sum()), ds.sizes["V"])
    cfg = {"params": P.params, "lift_law": Alt.lift_law, "coefficient_set": P.coefficient_set, "trim": trim}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, f"Vertigo equilibrium sweep, {Alt.lift_law} lift law (comparison)", "vertigo", cfg))


main(snakemake)  # noqa: F821
