"""The report section "beyond" (report/beyond.py, issue 24) on small hand-made artifacts."""
import numpy as np
import xarray as xr

from report import beyond


def test_absent_artifacts_give_no_section(tmp_path):
    assert beyond.context({"optimal": str(tmp_path / "none.nc")}, None, {}) is None


def test_trajectory_figure_is_matplotlib_in_the_house_style():
    """Issue 29 item 7: the section's charts are matplotlib figures (report/style.py), PNG-embedded."""
    from matplotlib.figure import Figure
    fig = beyond._trajectory_figure([("a", [0, 1, 2, 3], {"q": [0, 1, np.nan, 3]}, {})], {"q": 2.0})
    assert isinstance(fig, Figure) and len(fig.axes) == 6
    assert beyond._png(fig).startswith("data:image/png;base64,")


def test_pareto_end_points_and_paper_rows(tmp_path):
    sol = ["pareto_w0.10", "pareto_w0.90", "min_acceleration"]
    opt = xr.Dataset({
        "time": (("solution", "node"), np.tile(np.linspace(0, 1, 3), (3, 1))),
        **{v: (("solution", "node"), np.zeros((3, 3))) for v in ("airspeed", "theta", "alpha_w", "q", "altitude", "delta_m")},
        **{v: ("solution", np.array(x, float)) for v, x in {
            "tf": [8.0, 3.0, 15.0], "altitude_variation": [0.1, 4.0, 0.5], "t_hover": [7, 2.5, 14], "alpha_w_max": [20, 20, 17],
            "elevon_max": [10, 20, 15], "energy": [1, 2, 3], "acceleration_integral": [1, 2, 0.5], "constraint_violation": [0, 0, 0],
            "max_mesh_error": [0.01, 0.01, 0.02], "iterations": [30, 20, 10], "weight_time": [0.1, 0.9, 0],
            "weight_altitude": [0.9, 0.1, 0], "weight_acceleration": [0, 0, 1]}.items()},
        "status": ("solution", np.array(["Solve_Succeeded"] * 3)), "success": ("solution", np.ones(3, bool)),
        "rounds": ("solution", np.array(["N=2"] * 3)), "pareto": ("solution", np.array([True, True, False]))},
        coords={"solution": sol})
    opt.to_netcdf(tmp_path / "optimal.nc")
    ctx = beyond.context({"optimal": str(tmp_path / "optimal.nc")}, None, {})
    assert [e["solution"] for e in ctx["pareto_ends"]] == ["pareto_w0.90", "pareto_w0.10"]
    assert len(ctx["solutions"]) == 3
    assert ctx["figures"] and all(f["src"].startswith("data:image/png;base64,") for f in ctx["figures"])


def test_an_altitude_variation_below_the_resolution_is_printed_as_such():
    o = xr.Dataset({"altitude_variation": ((), 0.004), "altitude_resolution": ((), 0.03)})
    assert beyond._alt_text(o).startswith("< 0.03")
    o2 = xr.Dataset({"altitude_variation": ((), 0.5), "altitude_resolution": ((), 0.03)})
    assert beyond._alt_text(o2).startswith("0.5 (resolution 0.03")
