"""Issue 28: the sec. 5.0 Fig. 20 'good agreement' row (a criterion that can fail), and the uncertainty law
model_form (Iy, Cm_q uniform over the identification's subset-refit range)."""
import numpy as np
import pytest
import xarray as xr

from vtolstudy.claims.verdict import run_extractors
from vtolstudy.vertigo import uncertainty as U
from vtolstudy.vertigo.extract import EXTRACTORS


def _trim(alpha_of_V):
    V = np.round(np.arange(0.1, 13.01, 0.2), 10)
    V = np.append(V, 13.0)
    return xr.Dataset({"alpha": ("V", alpha_of_V(V)), "converged": ("V", np.ones(V.size, bool))}, coords={"V": V})


def run(cid, arts):
    e = run_extractors({cid: EXTRACTORS[cid]}, arts)[cid]
    return e.value, e.note


def test_fig20_agreement_passes_on_the_tunnel_points_and_fails_off_them():
    # through (13, 13), (9, 20), (4, 50) deg, piecewise linear: agreement
    good = lambda V: np.interp(V, [0.1, 4.0, 9.0, 13.0], [88.0, 50.0, 20.0, 13.0])
    v, note = run("V001-FIG20-AGREE", {"vertigo/trim": _trim(good)})
    assert v == 1.0 and "+0" in note
    # 3 deg lower everywhere (the model's lower equilibrium pitch): fails, and 1.9 deg lower still agrees
    v, note = run("V001-FIG20-AGREE", {"vertigo/trim": _trim(lambda V: good(V) - 3.0)})
    assert v == 0.0 and "-3" in note
    assert run("V001-FIG20-AGREE", {"vertigo/trim": _trim(lambda V: good(V) - 1.9)})[0] == 1.0
    # one point off (4 m/s) is enough to fail
    bad4 = lambda V: good(V) + np.where(np.abs(V - 4.0) < 1.0, 5.0, 0.0)
    assert run("V001-FIG20-AGREE", {"vertigo/trim": _trim(bad4)})[0] == 0.0


def test_model_form_law_draws_over_the_identified_range():
    ident = xr.Dataset({"Iy_range": ("bound", [0.038, 0.121]), "Cm_q_range": ("bound", [-2.53, 0.0])},
                       coords={"bound": ["low", "high"]})
    rng = U.model_form_ranges(ident)
    assert rng == {"Iy": (0.038, 0.121), "Cm_q": (-2.53, 0.0)}
    spec = {"Iy": {"law": "model_form"}, "Cm_q": {"law": "model_form"}}
    g = U.build_groups(spec, {"Iy": 0.056, "Cm_q": 0.0}, {}, [], model_form=rng)
    assert [(x.names, x.kind, x.law) for x in g] == [(("Iy",), "uniform", "model_form"),
                                                      (("Cm_q",), "uniform", "model_form")]
    d = U.draw(g, 200, seed=3)
    assert d["Iy"].min() >= 0.038 and d["Iy"].max() <= 0.121 and d["Iy"].max() - d["Iy"].min() > 0.07
    assert d["Cm_q"].max() <= 0.0 and d["Cm_q"].min() >= -2.53
    with pytest.raises(ValueError, match="model-form range"):
        U.build_groups(spec, {"Iy": 0.056, "Cm_q": 0.0}, {}, [], model_form={})
    assert U.model_form_ranges(xr.Dataset()) == {}
