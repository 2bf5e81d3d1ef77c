"""The COLREG DWA's candidate predictions and target clearances in one compiled pass.

`candidate_clearances` computes what `ColregDWAPlanner.plan` needs from the two predictions of
every (speed, heading change) candidate: the end state of the nominal prediction and, per target,
the smallest range over both predictions. The predictions are `prediction.predict_turn_and_hold`'s
(the nominal one with the present yaw rate and the yaw lag, the fast one at a smaller radius, at
once); targets keep their velocity. It equals `predict_turn_and_hold` followed by NumPy's ranges
to float rounding (tests/planning/colav/test_dwa_kernel.py) and is about ten times quicker on the
planner's grids (a few hundred candidates, 60 steps, 1-3 targets), where NumPy's per-call cost
dominates.

Frames world NED (x north, y east, heading clockwise from north); m, s, rad.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, error_model="numpy")
def _steerage(v: float, min_speed_mps: float, margin: float) -> float:
    """`prediction.steerage` of one speed."""
    if min_speed_mps <= 0.0:
        return 1.0
    s = (v - min_speed_mps) / (margin * min_speed_mps)
    return min(max(s, 0.0), 1.0)


@njit(cache=True, nogil=True, error_model="numpy")
def _path(
    x0: float, y0: float, psi0: float, v_row: np.ndarray, delta: float, dt: float, radius: float,
    min_speed_mps: float, margin: float, r0: float, decay_yaw: np.ndarray, lagged: bool,
    xs: np.ndarray, ys: np.ndarray, psis: np.ndarray,
) -> None:  # fmt: skip
    """One candidate's path (`predict_turn_and_hold` for one speed row and one heading change) into xs, ys, psis."""
    sign = 1.0 if delta > 0.0 else (-1.0 if delta < 0.0 else 0.0)
    turned = 0.0
    x, y = x0, y0
    last_psi, c, s = math.nan, 0.0, 0.0
    for k in range(v_row.shape[0]):
        v = v_row[k]
        target = sign * (v / radius * _steerage(v, min_speed_mps, margin))
        if lagged:
            target = target + (r0 - target) * decay_yaw[k]
        turned += target * dt
        psi = psi0 + (min(turned, delta) if delta >= 0.0 else max(turned, delta))
        if psi != last_psi:  # once the course is reached the heading holds: no new cos / sin
            c, s, last_psi = math.cos(psi), math.sin(psi), psi
        step = v * dt
        x += step * c
        y += step * s
        xs[k], ys[k], psis[k] = x, y, psi


@njit(cache=True, nogil=True, error_model="numpy")
def candidate_clearances(
    x0: float, y0: float, psi0: float, sog: float,
    speeds: np.ndarray, changes: np.ndarray, dt: float, n_steps: int,
    radius: float, fast_radius: float, speed_time_s: float, min_speed_mps: float, margin: float,
    yaw_rate_rad_s: float, yaw_time_s: float, target_pos: np.ndarray, target_vel: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """End states of the nominal predictions and the smallest range to each target over both predictions.

    Args:
        x0, y0, psi0, sog: own position (m), heading (rad), speed over ground (m/s) now.
        speeds: (V,) commanded speeds, m/s. changes: (W,) commanded heading changes, rad (> 0 starboard).
        dt, n_steps: the prediction times are dt, 2 dt, ..., n_steps dt (s).
        radius: turning radius of the nominal prediction, m; fast_radius: of the fast one (turning at once).
        speed_time_s: speed response time constant, s. min_speed_mps, margin: `prediction.steerage`.
        yaw_rate_rad_s: present yaw rate, rad/s; yaw_time_s: yaw response time constant of the nominal
            prediction, s (0: at once).
        target_pos, target_vel: (T, 2) target positions (m) and velocities (m/s), constant velocity.

    Returns:
        x_end, y_end, psi_end (V, W) of the nominal predictions at n_steps dt; d_min (T, V, W), m.
    """
    nv, nw, nt = speeds.shape[0], changes.shape[0], target_pos.shape[0]
    x_end = np.empty((nv, nw))
    y_end = np.empty((nv, nw))
    psi_end = np.empty((nv, nw))
    d_min = np.full((nt, nv, nw), np.inf)
    decay_v = np.empty(n_steps)
    decay_yaw = np.empty(n_steps)
    tx = np.empty((nt, n_steps))
    ty = np.empty((nt, n_steps))
    for k in range(n_steps):
        t = (k + 1) * dt
        decay_v[k] = math.exp(-(t - 0.5 * dt) / speed_time_s)
        decay_yaw[k] = math.exp(-(t - 0.5 * dt) / yaw_time_s) if yaw_time_s > 0.0 else 0.0
        for i in range(nt):
            tx[i, k] = target_pos[i, 0] + target_vel[i, 0] * t
            ty[i, k] = target_pos[i, 1] + target_vel[i, 1] * t
    v_row = np.empty(n_steps)
    xs, ys, ps = np.empty(n_steps), np.empty(n_steps), np.empty(n_steps)
    xf, yf, pf = np.empty(n_steps), np.empty(n_steps), np.empty(n_steps)
    for a in range(nv):
        for k in range(n_steps):
            v_row[k] = speeds[a] + (sog - speeds[a]) * decay_v[k]
        for b in range(nw):
            _path(x0, y0, psi0, v_row, changes[b], dt, radius, min_speed_mps, margin, yaw_rate_rad_s, decay_yaw,
                  yaw_time_s > 0.0, xs, ys, ps)  # fmt: skip
            _path(x0, y0, psi0, v_row, changes[b], dt, fast_radius, min_speed_mps, margin, 0.0, decay_yaw,
                  False, xf, yf, pf)  # fmt: skip
            x_end[a, b], y_end[a, b], psi_end[a, b] = xs[n_steps - 1], ys[n_steps - 1], ps[n_steps - 1]
            for i in range(nt):
                best = np.inf  # squared ranges; one square root at the end
                for k in range(n_steps):
                    dx, dy = xs[k] - tx[i, k], ys[k] - ty[i, k]
                    ex, ey = xf[k] - tx[i, k], yf[k] - ty[i, k]
                    best = min(best, dx * dx + dy * dy, ex * ex + ey * ey)
                d_min[i, a, b] = math.sqrt(best)
    return x_end, y_end, psi_end, d_min
