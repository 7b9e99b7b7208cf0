import numpy as np
import pandas as pd

from vtolstudy.claims.verdict import UNCERTAINTY_COLUMNS, add_uncertainty_bands


def test_bands_and_in_band95():
    t = pd.DataFrame({"claim_id": ["A", "B", "C", "D"], "published": [1.0, 5.0, 2.0, "yes"]})
    q = [[0.5, 1.1, 1.5], [1.0, 2.0, 3.0], [np.nan, np.nan, np.nan], [0.0, 1.0, 2.0]]
    out = add_uncertainty_bands(t, ["A", "B", "C", "D"], q)
    assert list(out.columns[-4:]) == list(UNCERTAINTY_COLUMNS)
    assert out.loc[0, "in_band95"] is True and out.loc[1, "in_band95"] is False
    assert out.loc[0, "q50"] == 1.1 and out.loc[1, "q975"] == 3.0
    assert out.loc[2, "q025"] is None and out.loc[2, "in_band95"] is None  # no finite band: no verdict
    assert out.loc[3, "in_band95"] is None  # a non-numeric published value is not judged
    assert list(t.columns) == ["claim_id", "published"]  # the input is not modified


def test_claims_without_band_stay_empty():
    t = pd.DataFrame({"claim_id": ["A", "Z"], "published": [1.0, 2.0]})
    out = add_uncertainty_bands(t, ["A"], [[0.0, 1.0, 2.0]])
    assert out.loc[1, "q50"] is None and out.loc[0, "in_band95"] is True
