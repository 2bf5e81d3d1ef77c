"""Deep comparison of `VesselService.state_snapshot()` values for the "a rejected call changes nothing" checks."""

from __future__ import annotations

import collections
import dataclasses
import math

import numpy as np


def state_diff(a, b, path: str = "state") -> str | None:
    """None if `a` and `b` are equal (NaN equals NaN, arrays by dtype, shape and value); else the
    path of the first difference, e.g. ``state['sim']['disturbances']['Drone1']``."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.shape != b.shape or a.dtype != b.dtype:
            return path
        return None if np.array_equal(a, b, equal_nan=a.dtype.kind in "fc") else path
    if type(a) is not type(b):
        return path
    if isinstance(a, dict):
        if list(a) != list(b):
            return path
        return next((d for k in a if (d := state_diff(a[k], b[k], f"{path}[{k!r}]"))), None)
    if isinstance(a, list | tuple | collections.deque):
        if len(a) != len(b):
            return path
        pairs = enumerate(zip(a, b, strict=True))
        return next((d for i, (x, y) in pairs if (d := state_diff(x, y, f"{path}[{i}]"))), None)
    if isinstance(a, float):
        return None if (a == b or (math.isnan(a) and math.isnan(b))) else path
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        names = [f.name for f in dataclasses.fields(a)]
        return state_diff([getattr(a, n) for n in names], [getattr(b, n) for n in names], path)
    if hasattr(a, "__dict__") and not isinstance(a, type):
        return state_diff(vars(a), vars(b), path)
    if hasattr(a, "__slots__"):
        return state_diff([getattr(a, s) for s in a.__slots__], [getattr(b, s) for s in b.__slots__], path)
    return None if a == b else path
