"""Compiled loops of the world core's traffic poses and contact screen (small arrays, many calls).

`linear_poses` moves straight-line traffic along its heading (what `WorldCore.traffic_poses` does for
every object that is not guided, model-driven or on waypoints); `traffic_near` is the traffic part of
`contacts.screen_contacts`. Both equal the NumPy expressions they replace to float rounding (tests in
tests/sim/test_traffic_kernels.py); they exist because the encounter benchmark calls them twice per
control period with one to three ships, where NumPy's per-call cost is most of the time.

Frames world NED (x north, y east, heading clockwise from north); m, s, rad.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def linear_poses(eta0: np.ndarray, speed: np.ndarray, t0: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Poses (n, T, 3) at times t (n,), s, of objects starting at eta0 (n, T, 3) at t0 (n, T), s.

    Objects with speed (n, T), m/s, not 0 move along their heading eta0[..., 2]; the others keep eta0.
    """
    out = eta0.copy()
    n, m = speed.shape
    for i in range(n):
        for j in range(m):
            u = speed[i, j]
            if u != 0.0:
                d = u * (t[i] - t0[i, j])
                out[i, j, 0] = eta0[i, j, 0] + d * math.cos(eta0[i, j, 2])
                out[i, j, 1] = eta0[i, j, 1] + d * math.sin(eta0[i, j, 2])
    return out


@njit(cache=True, nogil=True)
def traffic_near(
    p0: np.ndarray, p1: np.ndarray, radius: np.ndarray, travel: np.ndarray, start: np.ndarray, end: np.ndarray,
    speed: np.ndarray, tr_radius: np.ndarray, valid: np.ndarray, n_vessels: int, span_s: float, margin_m: float,
) -> np.ndarray:  # fmt: skip
    """Which of R vessel rows may have touched traffic during a chunk of `span_s` seconds.

    Args:
        p0, p1: (R, 2) vessel positions before and after the chunk, m; rows are n worlds x `n_vessels`.
        radius, travel: (R,) hull radius and distance sailed in the chunk, m.
        start, end: (n, T, 3) traffic poses of the n worlds before and after, m / rad.
        speed, tr_radius, valid: (n, T) the traffic's plan speed (m/s), radius (m) and padding mask.
        margin_m: extra reach, m.

    A row is near when, before or after the chunk, a valid object is closer than the sum of both radii,
    the vessel's travel, the object's sweep (plan speed x span, or the distance it sailed when larger)
    and the margin.
    """
    rows = p0.shape[0]
    near = np.zeros(rows, np.bool_)
    for r in range(rows):
        i = r // n_vessels
        for j in range(speed.shape[1]):
            if not valid[i, j]:
                continue
            sailed = math.hypot(end[i, j, 0] - start[i, j, 0], end[i, j, 1] - start[i, j, 1])
            reach = radius[r] + tr_radius[i, j] + travel[r] + max(speed[i, j] * span_s, sailed) + margin_m
            if (math.hypot(start[i, j, 0] - p0[r, 0], start[i, j, 1] - p0[r, 1]) < reach
                    or math.hypot(end[i, j, 0] - p1[r, 0], end[i, j, 1] - p1[r, 1]) < reach):  # fmt: skip
                near[r] = True
                break
    return near
