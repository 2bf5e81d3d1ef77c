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
            x_end[a, b], y_end[a, b], psi_end[a, b] = xs[n_steps - 1], ys[n_steps - 1], ps[n_steps - 1]
            if nt == 0:  # no target: the fast turn is only needed for the ranges
                continue
            _path(x0, y0, psi0, v_row, changes[b], dt, fast_radius, min_speed_mps, margin, 0.0, decay_yaw,
                  False, xf, yf, pf)  # fmt: skip
            for i in range(nt):
                best = np.inf  # squared ranges; one square root at the end
                for k in range(n_steps):
                    dx, dy = xs[k] - tx[i, k], ys[k] - ty[i, k]
                    ex, ey = xf[k] - tx[i, k], yf[k] - ty[i, k]
                    best = min(best, dx * dx + dy * dy, ex * ex + ey * ey)
                d_min[i, a, b] = math.sqrt(best)
    return x_end, y_end, psi_end, d_min


@njit(cache=True, nogil=True, error_model="numpy")
def _wrap_pi(a: float) -> float:
    """`colreg.geometry.wrap_pi` of one angle: (-pi, pi], rad."""
    return math.pi - ((math.pi - a) % (2.0 * math.pi))


_TWO_DEG = math.radians(2.0)
#: `Encounter` codes (asvsim.colreg.classify) the cost terms test.
_SAFE, _HEAD_ON, _OVERTAKING, _CROSSING_GIVE_WAY, _CROSSING_STAND_ON = 0, 1, 2, 4, 5


@njit(cache=True, nogil=True, error_model="numpy")
def candidate_costs(
    speeds: np.ndarray, course: np.ndarray, x_end: np.ndarray, y_end: np.ndarray, psi_end: np.ndarray,
    goal_x: float, goal_y: float, own_psi: float, own_sog: float, cruise: float, last_course: float,
    d_min: np.ndarray, target_pos: np.ndarray, target_vel: np.ndarray, t_end: float, r_min: np.ndarray,
    r_pref: np.ndarray, delta_app: np.ndarray, cpa_horizon: np.ndarray, start_course: np.ndarray,
    role: np.ndarray, locked: np.ndarray, weights: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The COLREG DWA's cost and clearance of every candidate (`dwa_colreg` module docstring, term by term).

    Args:
        speeds: (V,) commanded speeds, m/s. course: (W,) commanded courses, rad.
        x_end, y_end, psi_end: (V, W) nominal end states (`candidate_clearances`), m and rad.
        goal_x, goal_y: the waypoint, m. own_psi, own_sog: own heading (rad) and speed (m/s) now.
        cruise: cruise speed, m/s. last_course: the last commanded course, rad (nan: none yet).
        d_min: (T, V, W) smallest predicted range to each of the T targets in range, m.
        target_pos, target_vel: (T, 2) their positions (m) and velocities (m/s). t_end: horizon, s.
        r_min, r_pref, delta_app, cpa_horizon, start_course: (T,) the pair's minimum and preferred
            distances (m), readily-apparent course change (rad), CPA horizon (s) and own course when the
            encounter started (rad).
        role: (T,) own `Encounter` code towards each. locked: (T,) stand-on and not yet free to act.
        weights: goal, speed, hold, stand-on, obstacle, CPA, port, apparent, ahead.

    Returns:
        cost (V, W) and clearance (V, W): the smallest d_min / r_min over the targets (inf without one).
    """
    w_goal, w_speed, w_hold, w_stand, w_obst, w_cpa, w_port, w_app, w_ahead = (
        weights[0], weights[1], weights[2], weights[3], weights[4], weights[5], weights[6], weights[7], weights[8])
    nv, nw, nt = speeds.shape[0], course.shape[0], d_min.shape[0]
    cost = np.empty((nv, nw))
    clearance = np.full((nv, nw), np.inf)
    for a in range(nv):
        v = speeds[a]
        for b in range(nw):
            bearing = math.atan2(goal_y - y_end[a, b], goal_x - x_end[a, b])
            c = w_goal * abs(_wrap_pi(bearing - psi_end[a, b])) / math.pi
            c = c + w_speed * (cruise - v) / cruise
            if not math.isnan(last_course):  # hysteresis: keep the manoeuvre chosen before
                c = c + w_hold * abs(_wrap_pi(course[b] - last_course)) / math.pi
            turn = _wrap_pi(course[b] - own_psi)
            vx, vy = v * math.cos(psi_end[a, b]), v * math.sin(psi_end[a, b])
            clear = np.inf
            for i in range(nt):
                d = d_min[i, a, b]
                clear = min(clear, d / r_min[i])
                alter = _wrap_pi(course[b] - start_course[i])
                if locked[i]:  # stand-on (Rule 17): keep course and speed
                    c = c + w_stand * (abs(alter) / math.pi + abs(v - own_sog) / cruise)
                    continue
                c = c + w_obst * r_pref[i] / max(d, 1e-6)
                dx = target_pos[i, 0] + target_vel[i, 0] * t_end - x_end[a, b]
                dy = target_pos[i, 1] + target_vel[i, 1] * t_end - y_end[a, b]
                wx, wy = vx - target_vel[i, 0], vy - target_vel[i, 1]
                w2 = wx * wx + wy * wy  # CPA after the horizon: `vo.min_distance`
                t = (dx * wx + dy * wy) / max(w2, 1e-12) if w2 > 1e-12 else 0.0
                t = min(max(t, 0.0), cpa_horizon[i])
                cpa = math.hypot(dx - wx * t, dy - wy * t)
                c = c + w_cpa * max(0.0, 1.0 - cpa / r_pref[i])
                r = role[i]
                if r == _SAFE and turn < -_TWO_DEG and cpa < 2 * r_pref[i]:
                    c = c + 0.1 * w_port  # no encounter yet: alterations to starboard are preferred
                if r == _HEAD_ON or r == _OVERTAKING or r == _CROSSING_GIVE_WAY:  # give-way (Rule 8)
                    small = abs(alter) > _TWO_DEG or v < 0.95 * cruise
                    if small and abs(alter) < delta_app[i] and v > 0.5 * cruise:
                        c = c + w_app
                if (r == _HEAD_ON or r == _CROSSING_GIVE_WAY or r == _CROSSING_STAND_ON) and alter < -_TWO_DEG:
                    c = c + w_port  # Rules 14, 15 and 17(c): no alteration to port
                if (r == _HEAD_ON or r == _CROSSING_GIVE_WAY) and (dx * wy - dy * wx) < 0.0 and cpa < 2 * r_pref[i]:
                    c = c + w_ahead  # passing ahead / starboard to starboard
            cost[a, b] = c
            clearance[a, b] = clear
    return cost, clearance
