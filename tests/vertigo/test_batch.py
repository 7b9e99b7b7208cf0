"""The batched trim (vtolstudy.vertigo.batch) equals the scalar reference solver point by point."""
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from vtolstudy.vertigo import batch
from vtolstudy.vertigo.trim import residuals, speed_grid, sweep

GRID = speed_grid(0.1, 13.0, 0.8)

sample = st.fixed_dictionaries({
    "Kp": st.floats(2.3, 2.9), "Kv": st.floats(1.0, 1.5), "CD0": st.floats(0.04, 0.07), "Ki": st.floats(0.25, 0.33),
    "chord": st.floats(0.45, 0.6), "Cm_dm": st.floats(-0.36, -0.28), "k_N": st.floats(0.2, 0.7),
    "x_prop": st.floats(0.1, 0.3), "mass": st.floats(1.4, 1.8), "lift_law": st.sampled_from(["linear", "polhamus"]),
})


def _scalar(s, params, coef):
    c = replace(coef, **{k: s[k] for k in ("Kp", "Kv", "CD0", "Ki", "chord", "Cm_dm")})
    p = replace(params, k_N=s["k_N"], x_prop=s["x_prop"], mass=s["mass"], lift_law=s["lift_law"])
    return p, c, sweep(GRID, p, c)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(samples=st.lists(sample, min_size=1, max_size=3).filter(lambda xs: len({x["lift_law"] for x in xs}) == 1))
def test_batched_equals_scalar(samples, params, coef):
    n = len(samples)
    arr = {k: np.array([s[k] for s in samples]) for k in samples[0] if k != "lift_law"}
    bp = batch.BatchParams.from_scalar(params, n, k_N=arr["k_N"], x_prop=arr["x_prop"], mass=arr["mass"],
                                       lift_law=samples[0]["lift_law"])
    bc = replace(coef, **{k: arr[k] for k in ("Kp", "Kv", "CD0", "Ki", "chord", "Cm_dm")})
    out = batch.sweep_batch(GRID, bp, bc, n)
    for j, s in enumerate(samples):
        p, c, pts = _scalar(s, params, coef)
        conv = np.array([pt.converged for pt in pts])
        assert np.array_equal(out["converged"][:, j], conv)
        for i, pt in enumerate(pts):
            if pt.converged:
                assert np.max(np.abs(out["Z"][i, :, j] - pt.z)) <= 1e-9, (i, out["Z"][i, :, j] - pt.z)
                # the batched residual is the scalar residual function's, at the batched point
                r = np.linalg.norm(residuals(out["Z"][i, :, j], GRID[i], p, c))
                assert r == pytest.approx(out["residual"][i, j], abs=1e-13)


def test_failed_point_is_flagged_not_dropped(params, coef):
    # sample 1 has an undefined chord: every point fails, is kept and flagged, and does not
    # disturb sample 0; with one Newton step allowed, no point reaches the tolerance
    bc = replace(coef, chord=np.array([coef.chord, np.nan]))
    bp = batch.BatchParams.from_scalar(params, 2)
    out = batch.sweep_batch(GRID, bp, bc, 2)
    assert out["converged"][:, 0].all() and not out["converged"][:, 1].any()
    assert out["Z"].shape == (GRID.size, 10, 2) and np.all(out["residual"][:, 1] > 1e-10)
    one = batch.sweep_batch(GRID, batch.BatchParams.from_scalar(params, 1), coef, 1, max_iter=1)
    assert not one["converged"].any() and np.all(np.isfinite(one["residual"]))


def test_bad_batch_params(params):
    with pytest.raises(ValueError, match="vertigo.params.mass"):
        batch.BatchParams.from_scalar(params, 3, mass=np.array([1.6, -1.0, 1.6]))
    with pytest.raises(ValueError, match="eta"):
        batch.BatchParams.from_scalar(params, 2, eta=np.array([0.5, 1.5]))
