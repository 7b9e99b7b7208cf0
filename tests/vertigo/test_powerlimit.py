"""The power-limit search finds the first throttle-1 crossing wherever it lies (issue 29, item 2)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from vtolstudy.vertigo.powerlimit import find_power_limit, limit_variables
import sys
from pathlib import Path

from vtolstudy.vertigo.trim import TrimPoint, speed_grid

sys.path.insert(0, str(Path(__file__).parent))


def synthetic(V_lim, slope=0.08):
    """A model whose throttle is linear in V and reaches 1 at V_lim: throttle = 1 + slope (V - V_lim)."""
    thr = lambda V: 1.0 + slope * (V - V_lim)
    solve = lambda V, guess: TrimPoint(V, np.array([thr(V), 0.1, 0, 0, 1.0, 0, 0, 0, 0, 0]), 0.0, True)
    throttle_of = lambda z, V: float(z[0])
    return solve, throttle_of


def points(grid, solve):
    return [solve(V, None) for V in grid]


GRID = speed_grid(0.1, 13.0, 0.2)


def test_limit_inside_the_grid():
    """The crossing at 12.93 m/s lies between grid points 12.9 and 13.0: found there (the search before
    looked only beyond 13.0 and reported none)."""
    solve, thr = synthetic(12.93)
    res = find_power_limit(points(GRID, solve), solve, None, 0.2, 40.0, throttle_of=thr)
    assert res["where"] == "grid"
    assert res["V_limit"] == pytest.approx(12.93, abs=1e-5)
    assert res["bracket"] == (pytest.approx(12.9), pytest.approx(13.0))
    assert limit_variables(res, 0.2)["V_max_powered"][1] == 12


def test_limit_early_in_the_grid_is_the_first_crossing():
    """A throttle that crosses 1 at 5.05 m/s: the first crossing, not the end of the grid."""
    solve, thr = synthetic(5.05)
    res = find_power_limit(points(GRID, solve), solve, None, 0.2, 40.0, throttle_of=thr)
    assert res["where"] == "grid" and res["V_limit"] == pytest.approx(5.05, abs=1e-5)


def test_limit_at_the_last_point():
    """Throttle exactly 1 at the last grid point: the limit is that point."""
    solve, thr = synthetic(13.0)
    res = find_power_limit(points(GRID, solve), solve, None, 0.2, 40.0, throttle_of=thr)
    assert res["where"] == "grid" and res["V_limit"] == pytest.approx(13.0, abs=1e-9)


def test_limit_beyond_the_grid():
    """The whole grid powered: the sweep is continued and the crossing at 17.37 m/s located."""
    solve, thr = synthetic(17.37)
    res = find_power_limit(points(GRID, solve), solve, None, 0.5, 40.0, throttle_of=thr)
    assert res["where"] == "continuation"
    assert res["V_limit"] == pytest.approx(17.37, abs=1e-5)
    assert res["bracket"] == (pytest.approx(17.0), pytest.approx(17.5))
    assert res["V"].size > 0 and np.all(res["throttle"][:-1] < 1)


def test_no_limit():
    """The throttle stays below 1 up to the search bound: no limit, said so."""
    solve, thr = synthetic(80.0, slope=0.001)
    res = find_power_limit(points(GRID, solve), solve, None, 1.0, 40.0, throttle_of=thr)
    assert res["where"] == "none" and math.isnan(res["V_limit"])
    assert "below 1 up to 40" in res["reason"]
    assert math.isnan(limit_variables(res, 1.0)["V_max_powered"][1])


def test_no_powered_state_at_all_and_unconverged_points_are_skipped():
    solve, thr = synthetic(-1.0)
    res = find_power_limit(points(GRID, solve), solve, None, 0.2, 40.0, throttle_of=thr)
    assert res["where"] == "start" and math.isnan(res["V_limit"])
    # an unconverged point at the crossing: the bracket spans the converged neighbours
    solve, thr = synthetic(7.05)
    pts = points(GRID, solve)
    i = int(np.argmin(np.abs(GRID - 7.1)))
    pts[i] = replace(pts[i], converged=False)
    res = find_power_limit(pts, solve, None, 0.2, 40.0, throttle_of=thr)
    assert res["V_limit"] == pytest.approx(7.05, abs=1e-5)
    assert res["bracket"] == (pytest.approx(6.9), pytest.approx(7.3))


def test_the_actuator_disk_has_no_limit(params):
    with pytest.raises(ValueError, match="blade_element"):
        find_power_limit([TrimPoint(1.0, np.zeros(10), 0.0, True)], None, params, 0.2, 40.0)


def test_the_model_limit_inside_the_sweep_is_found(params, coef):
    """The blade-element tunnel sweep with a weak battery (7.8 V): the throttle crosses 1 inside the
    0.1-16 m/s grid. The search finds it there (the state at the limit needs throttle 1), where the
    continuation from the last grid point alone finds none (it starts beyond the limit)."""
    from test_bladeelement import MOTOR, be_params   # noqa: E402  (the test module's propeller and motor)
    from vtolstudy.vertigo.bladeelement import electrical_power_be
    from vtolstudy.vertigo.powerlimit import continue_to_limit
    from vtolstudy.vertigo.tunnel import solve_tunnel_point, tunnel_sweep

    p = replace(be_params(params), motor=replace(MOTOR, voltage=7.8))
    pts = tunnel_sweep(speed_grid(0.1, 16.0, 0.5), p, coef)
    solve = lambda V, g: solve_tunnel_point(V, np.delete(g, 8), p, coef, 0.0)
    res = find_power_limit(pts, solve, p, 0.5, 40.0)
    assert res["where"] == "grid" and 13.0 < res["V_limit"] < 16.0
    lo, hi = res["bracket"]
    assert hi - lo == pytest.approx(0.5) and lo <= res["V_limit"] <= hi
    at = solve(res["V_limit"], pts[int(np.argmin([abs(q.V - lo) for q in pts]))].z)
    thr = float(electrical_power_be(p.propeller, p.motor, at.z[0], at.V, at.z[1], at.z[4], p.rho)["throttle"])
    assert thr == pytest.approx(1.0, abs=1e-4)
    old = continue_to_limit(solve, pts[-1].V, pts[-1].z, p, 0.5, 40.0)
    assert math.isnan(old["V_limit"])   # what the search before this issue reported
