"""Shape checks of a swept state matrix and its validity flags (used by vtolstudy.linear.modes).

Pure functions: xarray objects / arrays in, checked arrays out, ValueError naming the fault."""
from __future__ import annotations

import numpy as np
import xarray as xr


def _check_valid(valid, A: xr.DataArray, sweep: str | None) -> np.ndarray:
    if sweep is None:
        if valid is None:
            return np.array([True])
        v = np.asarray(valid.values if isinstance(valid, xr.DataArray) else valid, dtype=bool)
        if v.size != 1:
            raise ValueError("valid must be a single flag for a single matrix")
        return v.reshape(1)
    N = A.sizes[sweep]
    if valid is None:
        return np.ones(N, dtype=bool)
    if isinstance(valid, xr.DataArray):
        if valid.dims != (sweep,):
            raise ValueError(f"valid must have the single dim '{sweep}' of A; it has {valid.dims}")
        if sweep in valid.coords and sweep in A.coords and not np.array_equal(
                np.asarray(valid[sweep].values), np.asarray(A[sweep].values)):
            raise ValueError(f"valid and A have different '{sweep}' coordinates")
        v = valid.values
    else:
        v = np.asarray(valid)
    if v.shape != (N,):
        raise ValueError(f"valid must have {N} entries (one per '{sweep}' point); it has shape {v.shape}")
    if v.dtype != bool:
        v_num = np.asarray(v, dtype=float)
        if not np.all(np.isin(v_num, (0.0, 1.0))):
            raise ValueError("valid must be boolean (or 0/1)")
        v = v_num.astype(bool)
    return v.astype(bool)


def _check_square(A: xr.DataArray):
    if A.sizes["state"] != A.sizes["state_in"]:
        raise ValueError(f"A must be square in (state, state_in); sizes are "
                         f"{A.sizes['state']} x {A.sizes['state_in']}")
    if "state" in A.coords and "state_in" in A.coords:
        a = [str(x) for x in A["state"].values]
        b = [str(x) for x in A["state_in"].values]
        if a != b:
            raise ValueError(f"A's state and state_in coordinates differ: {a} vs {b}")
