"""Generic linear vehicles: derivative tables and A, B matrices -> the project's linear model."""
import io
import math
import subprocess
import sys
import shutil
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from vtolstudy.linear import vehicle as lv
from vtolstudy.linear.modes import modal_analysis

REPO = Path(__file__).resolve().parents[2]

DERIV_CSV = """force,variable,value,unit
Fx,u,-0.9,N s m-1
Fx,w,0.4,N s m-1
Fx,q,0.2,N s rad-1
Fz,u,-1.5,N s m-1
Fz,w,-6.0,N s m-1
Fz,q,-0.8,N s rad-1
My,u,0.05,N s
My,w,-0.7,N s
My,q,-1.9,N m s rad-1
Fx,dT,1.0,N N-1
Fz,dT,-0.1,N N-1
My,dT,0.02,m
Fx,de,0.0,N rad-1
Fz,de,-3.0,N rad-1
My,de,-4.0,N m rad-1
"""

MATRIX_CSV = """matrix,row,col,value
A,x1,x1,-1.0
A,x1,x2,2.0
A,x2,x1,-2.0
A,x2,x2,-0.5
B,x1,c,0.0
B,x2,c,1.0
"""


def table(text=DERIV_CSV):
    return pd.read_csv(io.StringIO(text))


def test_derivatives_to_matrix_against_hand_built():
    m, Iy, u, w, th, g = 4.0, 0.5, 12.0, 1.5, 7.0, 9.81
    ds = lv.linear_from_derivatives(table(), m, Iy, u, w, th, g)
    t = math.radians(th)
    Bp = np.array([[-0.9, 0.4, 0.2 - m * w, -m * g * math.cos(t)],
                   [-1.5, -6.0, -0.8 + m * u, -m * g * math.sin(t)],
                   [0.05, -0.7, -1.9, 0.0],
                   [0.0, 0.0, 1.0, 0.0]])
    A_hand = Bp / np.array([[m], [m], [Iy], [1.0]])
    G_hand = np.array([[1.0, 0.0], [-0.1, -3.0], [0.02, -4.0], [0.0, 0.0]]) / np.array([[m], [m], [Iy], [1.0]])
    np.testing.assert_allclose(ds["A"].isel(theta=0).values, A_hand, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(ds["B"].isel(theta=0).values, G_hand, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(ds["B_paper"].isel(theta=0).values, Bp, rtol=1e-14)
    assert list(ds["state"].values) == ["u", "w", "q", "theta"] and list(ds["input"].values) == ["dT", "de"]
    assert ds["A"].dims == ("theta", "state", "state_in") and ds["B"].dims == ("theta", "state", "input")
    assert float(ds["theta"][0]) == th and ds["theta"].attrs["units"] == "degree"
    for v in ds.data_vars:
        assert "units" in ds[v].attrs and "long_name" in ds[v].attrs


def test_sweep_with_extra_control_derivatives():
    ctrl = {"Om": {"Fx": [0.0, 0.1], "Fz": [-1.0, -1.1], "My": [0.3, 0.2]}}
    ds = lv.linear_from_derivatives(table(), 4.0, 0.5, 0.0, 0.0, [0.0, 5.0], 9.81, control=ctrl,
                                    input_units={"Om": "rad s-1"})
    assert list(ds["input"].values) == ["dT", "de", "Om"]
    assert ds["B"].sel(theta=5.0, state="w", input="Om").item() == pytest.approx(-1.1 / 4.0)
    assert ds["B"].sel(theta=0.0, state="q", input="Om").item() == pytest.approx(0.3 / 0.5)
    assert ds["input_unit"].sel(input="Om").item() == "rad s-1"
    assert ds["A"].sel(theta=5.0, state="w", state_in="theta").item() == pytest.approx(-9.81 * math.sin(math.radians(5)))


@pytest.mark.parametrize("drop,msg", [("Fz,w", r"missing derivative\(s\) dFz/dw"), ("My,de", r"missing derivative\(s\) dMy/dde")])
def test_missing_derivative_is_named(drop, msg):
    text = "\n".join(l for l in DERIV_CSV.splitlines() if not l.startswith(drop + ",")) + "\n"
    with pytest.raises(ValueError, match=msg):
        lv.linear_from_derivatives(table(text), 4.0, 0.5, 0.0, 0.0, 0.0, 9.81)


def test_duplicated_derivative_is_named():
    with pytest.raises(ValueError, match=r"duplicated derivative\(s\) dMy/dq"):
        lv.derivatives_from_table(table(DERIV_CSV + "My,q,-2.0,N m s rad-1\n"))


def test_unknown_force_theta_variable_and_nan():
    with pytest.raises(ValueError, match=r"unknown force\(s\) \['Fy'\]"):
        lv.derivatives_from_table(table(DERIV_CSV + "Fy,u,1.0,x\n"))
    with pytest.raises(ValueError, match="'theta' are not inputs"):
        lv.derivatives_from_table(table(DERIV_CSV + "Fx,theta,1.0,x\n"))
    with pytest.raises(ValueError, match="dFx/du is not a finite number"):
        lv.derivatives_from_table(table(DERIV_CSV.replace("Fx,u,-0.9", "Fx,u,abc")))
    with pytest.raises(ValueError, match="missing column"):
        lv.derivatives_from_table(pd.DataFrame({"force": ["Fx"], "value": [1.0]}))


@pytest.mark.parametrize("m,Iy,name", [(0.0, 0.5, "mass"), (-2.0, 0.5, "mass"), (4.0, 0.0, "Iy"), (4.0, -1.0, "Iy")])
def test_non_positive_mass_or_inertia(m, Iy, name):
    with pytest.raises(ValueError, match=f"{name}.*must be a finite number > 0"):
        lv.linear_from_derivatives(table(), m, Iy, 0.0, 0.0, 0.0, 9.81)


def test_matrices_form_and_its_errors():
    ds = lv.linear_from_matrices(table(MATRIX_CSV), 3.0)
    np.testing.assert_array_equal(ds["A"].isel(theta=0).values, [[-1.0, 2.0], [-2.0, -0.5]])
    np.testing.assert_array_equal(ds["B"].isel(theta=0).values, [[0.0], [1.0]])
    with pytest.raises(ValueError, match=r"missing entry A\[x2,x1\]"):
        lv.linear_from_matrices(table(MATRIX_CSV.replace("A,x2,x1,-2.0\n", "")))
    with pytest.raises(ValueError, match=r"duplicated entry B\[x2,c\]"):
        lv.linear_from_matrices(table(MATRIX_CSV + "B,x2,c,2.0\n"))
    with pytest.raises(ValueError, match="must be square"):
        lv.linear_from_matrices(table(MATRIX_CSV + "A,x1,x3,1.0\n"))
    with pytest.raises(ValueError, match="unknown matrix"):
        lv.linear_from_matrices(table(MATRIX_CSV + "C,x1,x1,1.0\n"))
    no_b = lv.linear_from_matrices(table("\n".join(l for l in MATRIX_CSV.splitlines() if not l.startswith("B")) + "\n"))
    assert "B" not in no_b


TEST_CONFIG = """
generic_vehicles:
  demo:
    kind: derivatives
    file: data/demo.csv
    mass:       {value: 4.0,  unit: kg,     source: assumed}
    Iy:         {value: 0.5,  unit: kg m2,  source: assumed}
    u_trim:     {value: 12.0, unit: m s-1,  source: assumed}
    w_trim:     {value: 1.5,  unit: m s-1,  source: assumed}
    theta_trim: {value: 7.0,  unit: degree, source: assumed}
    g:          {value: 9.81, unit: m s-2,  source: assumed}
  mat:
    kind: matrices
    file: data/mat.csv
    theta_trim: {value: 0.0, unit: degree, source: assumed}
"""


def test_generic_vehicle_from_test_config_runs_through_modes():
    cfg = yaml.safe_load(TEST_CONFIG)
    e = cfg["generic_vehicles"]["demo"]
    ds = lv.generic_linear("demo", e, table())
    modes = modal_analysis(ds["A"])
    eig = np.sort_complex((modes["eig_real"] + 1j * modes["eig_imag"]).isel(theta=0).values)
    np.testing.assert_allclose(eig, np.sort_complex(np.linalg.eigvals(ds["A"].isel(theta=0).values)), atol=1e-12)
    assert modes.attrs["sweep_dim"] == "theta"
    mat = lv.generic_linear("mat", cfg["generic_vehicles"]["mat"], table(MATRIX_CSV))
    mm = modal_analysis(mat["A"])
    np.testing.assert_allclose(np.sort_complex((mm["eig_real"] + 1j * mm["eig_imag"]).isel(theta=0).values),
                               np.sort_complex(np.linalg.eigvals([[-1.0, 2.0], [-2.0, -0.5]])), atol=1e-12)
    from vtolstudy.linear.lqr import lqr_sweep
    out = lqr_sweep(mat, np.eye(2), np.eye(1))
    assert bool(out["cl_all_stable"])


def test_generic_entry_errors():
    cfg = yaml.safe_load(TEST_CONFIG)["generic_vehicles"]
    with pytest.raises(ValueError, match="generic_vehicles.demo.kind is 'tables'"):
        lv.generic_linear("demo", {**cfg["demo"], "kind": "tables"}, table())
    bad = {k: v for k, v in cfg["demo"].items() if k != "Iy"}
    with pytest.raises(ValueError, match="generic_vehicles.demo.Iy is required"):
        lv.generic_linear("demo", bad, table())
    with pytest.raises(ValueError, match="reserved"):
        lv.generic_linear("ducted", cfg["demo"], table())
    with pytest.raises(ValueError, match="mass must be a finite number > 0"):
        lv.generic_linear("demo", {**cfg["demo"], "mass": {"value": -1.0}}, table())


def test_example_files_are_the_documented_tables():
    """docs/generic_vehicles.md's examples exist under data/generic/ and are these tables."""
    assert (REPO / "data/generic/demo_derivatives.csv").read_text() == DERIV_CSV
    assert (REPO / "data/generic/toy_ab.csv").read_text() == MATRIX_CSV
    doc = (REPO / "docs/generic_vehicles.md").read_text()
    for f in ("data/generic/demo_derivatives.csv", "data/generic/toy_ab.csv", "config/generic_example.yaml"):
        assert f in doc and (REPO / f).is_file()


def _example_entries():
    return yaml.safe_load((REPO / "config/generic_example.yaml").read_text())["generic_vehicles"]


def test_us_customary_vehicle_keeps_ft_s_and_has_the_same_roots():
    """The same vehicle in lbf/ft/slug: eigenvalues are unit-free, the states stay in ft s-1."""
    e = _example_entries()
    si = lv.generic_linear("demo", e["demo"], pd.read_csv(REPO / e["demo"]["file"]))
    us = lv.generic_linear("demo_imperial", e["demo_imperial"], pd.read_csv(REPO / e["demo_imperial"]["file"]))
    ev = lambda ds: np.sort_complex(np.linalg.eigvals(ds["A"].isel(theta=0).values))
    np.testing.assert_allclose(ev(us), ev(si), rtol=1e-8, atol=1e-10)
    assert list(us["state_unit"].values) == ["ft s-1", "ft s-1", "rad s-1", "rad"]
    assert list(si["state_unit"].values) == ["m s-1", "m s-1", "rad s-1", "rad"]
    assert "lbf" in us["B_paper"].attrs["units"] and "slug" in us["M_paper"].attrs["units"]
    assert "dFx/du: lbf s ft-1" in us.attrs["table_units"]


def test_mixed_unit_systems_are_refused():
    e = _example_entries()["demo_imperial"]
    bad = {**e, "g": {"value": 9.81, "unit": "m s-2", "source": "assumed"}}
    with pytest.raises(ValueError, match=r"generic_vehicles.x.g.unit is 'm s-2' but u_trim is in ft s-1"):
        lv.generic_linear("x", bad, pd.read_csv(REPO / e["file"]))


@pytest.mark.workflow
def test_generic_example_through_the_pipeline_and_the_report(tmp_path):
    """config/generic_example.yaml through the real Snakefile: linear_generic, modes, lqr, and the
    generic section of the report (modes named by their physics, units, closed-loop class)."""
    sys.path.insert(0, str(REPO / "tests" / "workflow"))
    from test_workflow import _copy_project, _small_config, snakemake
    _copy_project(tmp_path)
    shutil.copytree(REPO / "data", tmp_path / "data", dirs_exist_ok=True)
    cfg = yaml.safe_load((tmp_path / "config/config.yaml").read_text())
    (tmp_path / "config/config.yaml").write_text(yaml.safe_dump(_small_config(cfg), sort_keys=False))
    targets = [f"results/{v}/{n}.nc" for v in ("demo", "demo_imperial", "toy_ab") for n in ("linear", "modes")]
    snakemake(tmp_path, *targets, "results/toy_ab/lqr.nc", "results/demo/lqr.nc",
              "--configfile", "config/generic_example.yaml")
    with xr.open_dataset(tmp_path / "results/demo_imperial/linear.nc") as lin, \
            xr.open_dataset(tmp_path / "results/demo_imperial/modes.nc") as m:
        assert list(lin["state_unit"].values) == ["ft s-1", "ft s-1", "rad s-1", "rad"]
        e = np.sort_complex(np.linalg.eigvals(lin["A"].isel(theta=0).values))
        np.testing.assert_allclose(np.sort_complex((m["eig_real"] + 1j * m["eig_imag"]).isel(theta=0).values), e,
                                   atol=1e-12)
        assert "mode_name" in m and "config_sha256" in lin.attrs
    with xr.open_dataset(tmp_path / "results/toy_ab/lqr.nc") as q:
        assert str(q["cl_stability"].values[0]) == "stable"
    assert (tmp_path / "logs/demo/linear_generic.log").exists()
    # a bad table fails with a one-line message naming the derivative (after check_data re-hashes it)
    f = tmp_path / "data/generic/demo_derivatives.csv"
    f.write_text(DERIV_CSV.replace("Fz,w,-6.0,N s m-1\n", ""))
    run = snakemake(tmp_path, "results/demo/linear.nc", "--configfile", "config/generic_example.yaml",
                    check=False)
    assert run.returncode != 0 and "demo_derivatives.csv changed: expected sha256" in run.stderr + run.stdout
