"""identify: pitch inertia and damping from the 13 m/s eigenvalues -> results/vertigo/identified.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import _vertigo  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.claims.table import eigen_targets  # noqa: E402
from vtolstudy.vertigo.dynamics import DynamicParams, linearization_family, trim_state  # noqa: E402
from vtolstudy.vertigo.identify import EIG13_TARGETS, fit_dynamics, identification_record  # noqa: E402



def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    P = snakemake.params
    dcfg = P.dynamics
    try:
        claims = pd.read_csv(snakemake.input.claims)
        targets = eigen_targets(claims, EIG13_TARGETS)
        p, coef, _ = _vertigo.load_model(snakemake.input, P)
        mode = dcfg["thrust_input"]
        DynamicParams(dcfg["Iy"]["value"], dcfg["Cm_q"]["value"], mode)  # validates the initial guess
        with xr.open_dataset(snakemake.input.trim, engine="netcdf4") as trim:
            trim = trim.load()
        i = int(np.argmin(np.abs(trim["V"].values - dcfg["fit_speed"])))
        V = float(trim["V"][i])
        if abs(V - dcfg["fit_speed"]) > 1e-6:
            raise ValueError(f"vertigo.dynamics.fit_speed {dcfg['fit_speed']} m/s is not a trim point (nearest {V})")
        if not bool(trim["converged"][i]):
            raise ValueError(f"the trim point V = {V} m/s used for identification did not converge")
        x0, u0 = trim_state(V, np.radians(float(trim["alpha"][i])), float(trim["thrust"][i]),
                            np.radians(float(trim["delta_m"][i])), p, DynamicParams(1.0, 0.0, mode))
        system_of = linearization_family(x0, u0, p, coef, mode)   # exact: two linearisations, not one per guess
        bounds = (tuple(dcfg["Iy"]["bounds"]), tuple(dcfg["Cm_q"]["bounds"]))
        fit = fit_dynamics(system_of, targets, [tuple(s) for s in dcfg["starts"]], bounds)
        # issue 28: scaled errors, the subset refits, the model-form range and the hover roots' reach over it
        h = int(np.argmin(np.abs(trim["V"].values - float(trim["V"].min()))))
        xh, uh = trim_state(float(trim["V"][h]), np.radians(float(trim["alpha"][h])), float(trim["thrust"][h]),
                            np.radians(float(trim["delta_m"][h])), p, DynamicParams(1.0, 0.0, mode))
        hover_of = linearization_family(xh, uh, p, coef, mode)
        record = identification_record(system_of, targets, [tuple(s) for s in dcfg["starts"]], bounds, fit,
                                       hover_of if bool(trim["converged"][h]) else None)
    except ValueError as exc:
        _common.fail(str(exc))
    log.info("Iy = %.5f +- %.5f kg m2, Cm_q = %.4f +- %.4f, cost %.4g, chi2 %.4g on %d informative residuals - 2 "
             "parameters = %d dof, chi2_red %.4g (misfit, not folded into the errors), jacobian rank %d/2, eigenvalues %s",
             fit["Iy"], fit["Iy_stderr"], fit["Cm_q"], fit["Cm_q_stderr"], fit["cost"], fit["chi2"], fit["n_residuals"],
             fit["dof"], fit["chi2_reduced"], fit["jac_rank"], np.round(fit["eigenvalues"], 4))
    eig = np.sort_complex(fit["eigenvalues"])
    ds = xr.Dataset({
        "Iy": ((), fit["Iy"], {"units": "kg m2", "long_name": "pitch moment of inertia (identified)"}),
        "Iy_stderr": ((), fit["Iy_stderr"], {"units": "kg m2", "long_name": "standard error of Iy"}),
        "Cm_q": ((), fit["Cm_q"], {"units": "rad-1", "long_name": "pitch-damping coefficient (identified)"}),
        "Cm_q_stderr": ((), fit["Cm_q_stderr"], {"units": "rad-1", "long_name": "standard error of Cm_q"}),
        "covariance": (("dyn_parameter", "dyn_parameter_in"), fit["covariance"], {
            "units": "SI (kg m2, rad-1 products)", "long_name": "covariance of (Iy, Cm_q), first order from the log-space fit, "
            "from the targets' tolerances only (not scaled by chi2_reduced)"}),
        "covariance_log": (("parameter", "parameter_in"), fit["covariance_log"], {
            "units": "1", "long_name": "covariance of the fit parameters (log Iy, log(-Cm_q + log_offset)); "
            "the law that keeps Iy > 0 and Cm_q < 0", "log_offset": fit["log_offset"]}),
        "cost": ((), fit["cost"], {"units": "1", "long_name": "0.5 * sum of squared tolerance-scaled residuals at the optimum"}),
        "chi2": ((), fit["chi2"], {"units": "1", "long_name": "sum of squared tolerance-scaled residuals at the optimum"}),
        "dof": ((), fit["dof"], {"units": "1", "long_name": "degrees of freedom: informative residuals - fitted parameters"}),
        "n_residuals": ((), fit["n_residuals"], {"units": "1", "long_name": "informative residuals (1 per real, 2 per complex target)"}),
        "chi2_reduced": ((), fit["chi2_reduced"], {"units": "1", "long_name": "reduced chi-square chi2 / dof: the misfit "
                                                   "(model-form error when >> 1); the errors are NOT scaled by it"}),
        "residuals": ("residual", fit["residuals"], {"units": "1", "long_name": "tolerance-scaled residuals (1 per real target, real and imag per complex one)"}),
        "jacobian_rank": ((), fit["jac_rank"], {"units": "1", "long_name": "numerical rank of the residual Jacobian (2 = well posed)"}),
        "jacobian_singular_values": ("parameter", fit["jac_singular_values"], {"units": "1", "long_name": "singular values of the Jacobian (log-parameters)"}),
        "fit_eig_real": ("mode", eig.real, {"units": "rad s-1", "long_name": "eigenvalues at the fit point, real part"}),
        "fit_eig_imag": ("mode", eig.imag, {"units": "rad s-1", "long_name": "eigenvalues at the fit point, imaginary part"}),
        "matched_real": ("target", np.array([m.real for m in fit["matched"]]), {"units": "rad s-1", "long_name": "model eigenvalue matched to each target, real part"}),
        "matched_imag": ("target", np.array([abs(m.imag) for m in fit["matched"]]), {"units": "rad s-1", "long_name": "model eigenvalue matched to each target, |imaginary part|"}),
    }, coords={"target": ("target", [t["claims"] for t in targets]), "parameter": ("parameter", ["log Iy", "log(-Cm_q)"]),
               "parameter_in": ("parameter_in", ["log Iy", "log(-Cm_q)"]),
               "dyn_parameter": ("dyn_parameter", ["Iy", "Cm_q"]), "dyn_parameter_in": ("dyn_parameter_in", ["Iy", "Cm_q"])})
    ds.attrs.update({"fit_speed": V, "thrust_input": mode, "success": int(fit["success"]), "at_bound": int(fit["at_bound"]),
                     "well_posed": int(fit["jac_rank"] == 2 and not fit["at_bound"])})
    ds = ds.merge(record)
    log.info("issue 28: chi2 %.4g, p %.3g; Birge-scaled Iy +- %.4g, Cm_q +- %.4g; Cm_q unbounded %.4g; model-form "
             "range Iy %s, Cm_q %s", fit["chi2"], fit["p_value"], fit["Iy_stderr_scaled"], fit["Cm_q_stderr_scaled"],
             float(record["Cm_q_unbounded"]), record["Iy_range"].values, record["Cm_q_range"].values)
    cfg = {"params": P.params, "lift_law": P.lift_law, "model": getattr(P, "model", None), "coefficient_set": P.coefficient_set, "dynamics": dcfg}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo identified dynamic parameters", "vertigo", cfg))


main(snakemake)  # noqa: F821
