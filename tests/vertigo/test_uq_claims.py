"""Propagation per sample equals the scalar pipeline; vectorised claim values equal the extractors."""
from dataclasses import asdict

import numpy as np
import pytest

from vtolstudy.linear.lqr import lqr_gain
from vtolstudy.vertigo import propagate as PR
from vtolstudy.vertigo import uq_claims
from vtolstudy.vertigo.dynamics import DynamicParams, linearize, trim_state
from vtolstudy.vertigo.extract import EXTRACTORS
from vtolstudy.vertigo.trim import speed_grid, sweep

Q = np.diag([1.0, 1.0, 4.0, 100.0, 1e-4])
R = np.diag([0.04, 4.0])
GRID = speed_grid(0.1, 13.0, 0.6)


@pytest.fixture
def nominal(params, coef):
    return {**{k: getattr(params, k) for k in PR.PHYSICAL}, **asdict(coef), "Iy": 0.05, "Cm_q": -2.0}


@pytest.fixture
def prop(nominal):
    rng = np.random.default_rng(3)
    n = 6
    values = {"Kp": 2.6 + rng.uniform(-0.05, 0.05, n), "x_prop": rng.uniform(0.15, 0.25, n),
              "Iy": 0.05 * (1 + 0.1 * rng.standard_normal(n)), "mass": 1.6 + rng.uniform(-0.05, 0.05, n)}
    return values, PR.propagate(values, nominal, GRID, Q, R)


@pytest.mark.parametrize("thrust_input, hub", [("thrust", False), ("power", True)])
def test_propagation_equals_scalar_pipeline(prop, nominal, params, coef, thrust_input, hub):
    from dataclasses import replace
    values, ds = prop
    if (thrust_input, hub) != ("thrust", False):
        ds = PR.propagate(values, nominal, GRID, Q, R, model={"hub_pitch_rate": hub}, thrust_input=thrust_input)
    for j in (0, 3):
        p = replace(params, x_prop=float(values["x_prop"][j]), mass=float(values["mass"][j]), np_hub=hub)
        c = replace(coef, Kp=float(values["Kp"][j]))
        dyn = DynamicParams(float(values["Iy"][j]), nominal["Cm_q"], thrust_input)
        pts = sweep(GRID, p, c)
        for i in (0, 7, GRID.size - 1):
            z = pts[i].z
            assert ds["alpha"].values[j, i] == pytest.approx(np.degrees(z[1]), abs=1e-8)
            x0, u0 = trim_state(GRID[i], z[1], z[0], z[8], p, dyn)
            A, B = linearize(x0, u0, p, c, dyn)
            lam = np.sort_complex(np.linalg.eigvals(A))
            got = ds["eig_real"].values[j, i] + 1j * ds["eig_imag"].values[j, i]
            assert np.max(np.abs(np.sort_complex(got) - lam)) <= 1e-6 * max(1, np.abs(lam).max())
            K, _, cl = lqr_gain(A, B, Q, R)[:3]
            gotc = ds["cl_eig_real"].values[j, i] + 1j * ds["cl_eig_imag"].values[j, i]
            assert np.max(np.abs(np.sort_complex(gotc) - np.sort_complex(cl))) <= 1e-6 * np.abs(cl).max()


def test_vectorised_claims_equal_extractors(prop):
    _, ds = prop
    fast = uq_claims.sample_claims(ds, EXTRACTORS)
    for j in range(ds.sizes["sample"]):
        arts = PR.pseudo_artifacts(ds, j)
        for k, cid in enumerate(uq_claims.CLAIMS):
            if cid == "cl_worst_real":
                ref = float(np.nanmax(ds["cl_eig_real"].values[j]))
            else:
                ref = {**EXTRACTORS, **uq_claims.TRIM_OUTPUTS}[cid](arts)[0]
            if ref is None:  # not reproducible on this grid (e.g. no point within 0.101 m/s of 4 m/s)
                assert np.isnan(fast[j, k]), cid
                continue
            assert fast[j, k] == pytest.approx(ref, rel=1e-9, abs=1e-9), cid


def test_unconverged_sample_goes_through_the_extractor(prop):
    _, ds = prop
    ds = ds.copy(deep=True)
    ds["converged"].values[2, 4] = False  # one failed point: that sample uses the extractors
    out = uq_claims.sample_claims(ds, EXTRACTORS)
    k = uq_claims.CLAIMS.index("trim:power_min")
    assert out[2, k] == pytest.approx(uq_claims.TRIM_OUTPUTS["trim:power_min"](PR.pseudo_artifacts(ds, 2))[0])
    k = uq_claims.CLAIMS.index("V001-AW-MAX")
    assert out[2, k] == pytest.approx(EXTRACTORS["V001-AW-MAX"](PR.pseudo_artifacts(ds, 2))[0])


def test_no_band_for_a_claim_at_another_condition():
    """Every propagated claim is computed at its own condition: a claim whose extractor reads the
    wind-tunnel artifact is one of the tunnel claims, computed from the propagation's tunnel sweep
    (issue 29), and no trimmed-condition definition serves a tunnel claim."""
    import inspect
    for cid in uq_claims.CLAIMS:
        if cid in EXTRACTORS:
            src = inspect.getsource(EXTRACTORS[cid].__wrapped__ if hasattr(EXTRACTORS[cid], "__wrapped__")
                                    else EXTRACTORS[cid])
            reads_tunnel = "TUNNEL" in src or "tunnel" in getattr(EXTRACTORS[cid], "__name__", "")
            assert reads_tunnel == (cid in uq_claims.TUNNEL_CLAIMS), cid
    fast_src = inspect.getsource(uq_claims._fast)
    assert not any(c in fast_src for c in uq_claims.TUNNEL_CLAIMS)


def test_chunked_and_unchunked_propagations_are_identical(nominal):
    """The scatter: every sample's result does not depend on which samples share its batch."""
    import xarray as xr

    from vtolstudy.vertigo import uncertainty as U
    spec = {"Kp": {"law": "printed"}, "x_prop": {"law": "range", "low": 0.15, "high": 0.25},
            "Iy": {"law": "fit"}, "Cm_q": {"law": "fit"}}
    groups = U.build_groups(spec, nominal, {"Kp": 0.05}, [(("Iy", "Cm_q"), [0.05, -2.0], [[1e-5, 0], [0, 1e-2]])])
    values = U.draw(groups, 7, seed=5)
    whole = PR.propagate(values, nominal, GRID, Q, R)
    parts = [PR.propagate({k: v[s] for k, v in values.items()}, nominal, GRID, Q, R) for s in U.chunk_slices(7, 3)]
    gathered = xr.concat(parts, dim="sample")
    for name in whole.data_vars:
        assert np.array_equal(whole[name].values, gathered[name].values, equal_nan=whole[name].dtype.kind == "f"), name
    fw = uq_claims.sample_claims(whole, EXTRACTORS)
    fg = np.concatenate([uq_claims.sample_claims(p, EXTRACTORS) for p in parts])
    assert np.array_equal(fw, fg, equal_nan=True)


def test_claim_units_are_udunits_and_those_of_the_claims_table():
    """The uq artifacts name each claim's unit (claim_unit): every one of CLAIMS, the table's for a V001 id."""
    from pathlib import Path

    import pandas as pd

    from vtolstudy.claims import cf
    from vtolstudy.vertigo.uq_claims import CLAIM_UNITS, CLAIMS

    assert sorted(CLAIM_UNITS) == sorted(CLAIMS)
    assert all(cf.parsable(u) for u in CLAIM_UNITS.values())
    table = pd.read_csv(Path(__file__).resolve().parents[2] / "data/published/claims_vertigo.csv").set_index("claim_id")
    for cid, unit in CLAIM_UNITS.items():
        if cid in table.index:
            assert table.loc[cid, "unit"] == unit, cid


def test_tunnel_claims_equal_the_tunnel_extractors(nominal):
    """Issue 29 item 3: the propagation's wind-tunnel claims (P-13, P-MIN, P-MIN-V) equal the tunnel
    extractors on each sample's pseudo tunnel artifact, for a fully converged sample (vectorised path)
    and for one with an unconverged point (the extractor itself)."""
    rng = np.random.default_rng(5)
    n = 3
    values = {"mass": 1.6 + rng.uniform(-0.05, 0.05, n), "Kp": 2.6 + rng.uniform(-0.05, 0.05, n)}
    V_t = np.round(np.concatenate([GRID, [13.6, 14.2]]), 9)
    ds = PR.propagate(values, nominal, GRID, Q, R, tunnel={"V": V_t, "delta_m": 0.0})
    assert "tunnel_throttle" not in ds    # the actuator disk: no throttle, no power limit
    conv = ds["tunnel_converged"].values.copy()
    conv[2, 4] = False                    # sample 2 takes the extractor path
    ds["tunnel_converged"] = (("sample", "V_tunnel"), conv)
    got = uq_claims.tunnel_claims(ds, EXTRACTORS)
    for j in range(n):
        arts = uq_claims._tunnel_pseudo(ds, j, 13.0)
        for cid in ("V001-P-13", "V001-P-MIN", "V001-P-MIN-V"):
            assert got[cid][j] == pytest.approx(EXTRACTORS[cid](arts)[0], rel=1e-12), (cid, j)
    assert np.isnan(got["V001-TUNNEL-VMAX"]).all()
