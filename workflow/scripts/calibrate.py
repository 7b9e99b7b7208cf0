"""calibrate: fit the Vertigo aerodynamic coefficient sets -> results/vertigo/aero.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402

import pandas as pd  # noqa: E402

from vtolstudy.vertigo.aero import WingCoefficients  # noqa: E402
from vtolstudy.vertigo.calibrate import (  # noqa: E402
    aero_dataset, external_fit, fit_chord, printed_precision, wing_to_disk_area_ratio
)
from vtolstudy.claims.table import calibration_target  # noqa: E402

CM_ZERO = "V001-CM-ZERO"


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    P = snakemake.params
    prm, paper, chord_cfg, ext_cfg = P.params, dict(P.paper), P.chord, P.external
    if P.selected not in ("paper", "external"):
        _common.fail(f"vertigo.aero.coefficient_set '{P.selected}' is not known; allowed: paper, external")
    try:
        claims = pd.read_csv(snakemake.input.claims)
        a0, sigma = calibration_target(claims, CM_ZERO)
        table = pd.read_csv(snakemake.input.wings)
        ratio = wing_to_disk_area_ratio(prm["wing_area"], prm["prop_diameter"])
        ext = external_fit(table, ext_cfg["aspect_ratio"], ext_cfg["alpha_min_deg"], ext_cfg["alpha_max_deg"], ratio)
        sets, errs, fits, covs = {}, {}, {}, {}
        base = {k: float(v) for k, v in paper.items()}
        for name, over in (("paper", {}), ("external", ext["values"])):
            vals = {**base, **{k: float(v) for k, v in over.items()}, "chord": float(chord_cfg["value"])}
            fit = fit_chord(WingCoefficients(**vals), prm["x_cg"], prm["ref_length"], a0, sigma, chord_cfg["bounds"])
            if not fit["success"]:
                _common.fail(f"calibrate: no chord within vertigo.aero.chord.bounds {chord_cfg['bounds']} makes "
                             f"Cm(CG) vanish at {a0} deg for the {name} set (fitted {fit['value']:.3f} m)")
            vals["chord"] = fit["value"]
            sets[name] = vals
            e = {k: printed_precision(v) for k, v in base.items()}
            if name == "external":
                e.update({k: float(v) for k, v in ext["stderr"].items()})
            e["chord"] = fit["stderr"]
            errs[name] = e
            covs[name] = ([] if name == "paper" else list(ext["covariance"])) + [(("chord",), [[fit["stderr"] ** 2]])]
            fits[name] = fit
            log.info("%s set: %s; chord %.4f +- %.4f m (Cm stable slope: %s)", name,
                     {k: round(v, 4) for k, v in vals.items()}, fit["value"], fit["stderr"], fit["stable_slope"])
        ds = aero_dataset(sets, errs, prm["x_cg"], prm["ref_length"], ext, ratio, P.selected, covs)
    except ValueError as exc:
        _common.fail(str(exc))
    ds.attrs.update({
        "chord_target_claim": CM_ZERO, "chord_target_alpha_deg": a0, "chord_target_sigma_deg": sigma,
        "chord_fit_cost_paper": fits["paper"]["cost"], "chord_fit_cost_external": fits["external"]["cost"],
        "external_aspect_ratio": ext_cfg["aspect_ratio"],
        "external_fit_range_deg": f"{ext_cfg['alpha_min_deg']}..{ext_cfg['alpha_max_deg']}",
        "external_wing_area_coefficients": str({k: round(float(v), 5) for k, v in ext["wing_values"].items()}),
    })
    cfg = {"params": prm, "paper": paper, "chord": chord_cfg, "external": ext_cfg, "selected": P.selected}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo aerodynamic coefficients", "vertigo", cfg))


main(snakemake)  # noqa: F821
