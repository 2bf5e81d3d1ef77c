"""Reference implementation of DWA for benchmarking and testing: a straightforward per-candidate loop.

Not a planner to use (see :mod:`asvsim.planning.dwa`): it is structured the way PythonRobotics'
``dwa_control`` is, and it is the baseline that ``asvsim bench dwa`` and ``tests/planning`` compare
:func:`asvsim.planning.dwa.plan` against. It is written for clarity, not speed: two nested Python loops
over the dynamic window, one Python loop over the 40 prediction steps of each candidate, and an obstacle
cost that measures the distance from every predicted position to every obstacle point.

It scores the same obstacle model as the vectorised planner: the obstacle points are the centres of the
occupied cells of an :class:`~asvsim.planning.ObstacleMap`, and each predicted position is snapped to the
centre of its grid cell (clipped to the grid) before measuring, which is exactly what the distance
transform stores. Cost (eq. 16 of the ASVSim paper), tie-breaking (first lowest in v-outer, omega-inner
order) and the fallback when every candidate collides (largest d_min) follow the vectorised planner's
documentation; the code shares nothing with it but the config object.
"""

from __future__ import annotations

import math

import numpy as np

from asvsim.planning.dwa import DWAConfig


def reference_window(v: float, w: float, c: DWAConfig) -> list[float]:
    """[v_lo, v_hi, w_lo, w_hi]: limits intersected with what one period of acceleration reaches."""
    lo_v = max(c.min_speed_mps, v - c.max_accel_mps2 * c.dt_s)
    hi_v = min(c.max_speed_mps, v + c.max_accel_mps2 * c.dt_s)
    lo_w = max(-c.max_yaw_rate_rad_s, w - c.max_yaw_accel_rad_s2 * c.dt_s)
    hi_w = min(c.max_yaw_rate_rad_s, w + c.max_yaw_accel_rad_s2 * c.dt_s)
    if hi_v < lo_v:
        lo_v = hi_v = min(max(v, c.min_speed_mps), c.max_speed_mps)
    if hi_w < lo_w:
        lo_w = hi_w = min(max(w, -c.max_yaw_rate_rad_s), c.max_yaw_rate_rad_s)
    return [lo_v, hi_v, lo_w, hi_w]


def motion(state: np.ndarray, v: float, w: float, dt: float) -> np.ndarray:
    """One step of the linear motion model: heading first, then position (NED, psi clockwise)."""
    new = state.copy()
    new[2] = state[2] + w * dt
    new[0] = state[0] + v * math.cos(new[2]) * dt
    new[1] = state[1] + v * math.sin(new[2]) * dt
    new[3] = v
    new[4] = w
    return new


def predict_trajectory(start: np.ndarray, v: float, w: float, c: DWAConfig) -> np.ndarray:
    """(K, 5) predicted states [x, y, psi, v, w] after steps 1..K (start excluded)."""
    rows = []
    state = start
    for _ in range(c.n_steps):
        state = motion(state, v, w, c.dt_s)
        rows.append(state)
    return np.array(rows)


def goal_cost(traj: np.ndarray, goal: np.ndarray) -> float:
    """|angle between the last heading and the bearing to the goal| (rad)."""
    bearing = math.atan2(goal[1] - traj[-1, 1], goal[0] - traj[-1, 0])
    diff = bearing - traj[-1, 2]
    return abs(math.atan2(math.sin(diff), math.cos(diff)))


def snapped(traj_xy: np.ndarray, origin: np.ndarray, res: float, shape: tuple[int, int]) -> np.ndarray:
    """Positions moved to the centre of the grid cell they fall in (clipped to the grid)."""
    i = np.clip(np.rint((traj_xy[:, 0] - origin[0]) / res), 0, shape[0] - 1)
    j = np.clip(np.rint((traj_xy[:, 1] - origin[1]) / res), 0, shape[1] - 1)
    return np.stack([origin[0] + i * res, origin[1] + j * res], axis=1)


def min_distance(points_xy: np.ndarray, obstacles: np.ndarray) -> float:
    """Smallest distance from any trajectory point to any obstacle point (inf without obstacles)."""
    if len(obstacles) == 0:
        return math.inf
    dx = points_xy[:, 0][:, None] - obstacles[:, 0][None, :]
    dy = points_xy[:, 1][:, None] - obstacles[:, 1][None, :]
    return float(np.min(np.hypot(dx, dy)))


def dwa_control_reference(
    eta_n: np.ndarray,
    speed_mps: float,
    yaw_rate_rad_s: float,
    goal_n: np.ndarray,
    obstacle_points_n: np.ndarray,
    grid_origin_n: np.ndarray,
    grid_resolution_m: float,
    grid_shape: tuple[int, int],
    config: DWAConfig,
) -> tuple[float, float, float, bool]:
    """Choose (v, omega) by looping over every candidate. Returns (v, omega, cost, feasible)."""
    c = config
    start = np.array([eta_n[0], eta_n[1], eta_n[2], speed_mps, yaw_rate_rad_s], dtype=np.float64)
    goal = np.asarray(goal_n, dtype=np.float64)
    obstacles = np.asarray(obstacle_points_n, dtype=np.float64).reshape(-1, 2)
    origin = np.asarray(grid_origin_n, dtype=np.float64)
    window = reference_window(speed_mps, yaw_rate_rad_s, c)
    speeds = np.arange(window[0], window[1], c.speed_resolution_mps)
    if speeds.size == 0:
        speeds = np.array([window[0]])
    yaw_rates = np.arange(window[2], window[3], c.yaw_rate_resolution_rad_s)
    if yaw_rates.size == 0:
        yaw_rates = np.array([window[2]])
    best_cost = math.inf
    best = None
    widest = -math.inf
    widest_cmd = (float(speeds[0]), float(yaw_rates[0]))
    for v in speeds:
        for w in yaw_rates:
            traj = predict_trajectory(start, float(v), float(w), c)
            d_min = min_distance(snapped(traj[:, :2], origin, grid_resolution_m, grid_shape), obstacles)
            if d_min > widest:
                widest = d_min
                widest_cmd = (float(v), float(w))
            if d_min <= c.d_threshold_m:
                obstacle = math.inf
            else:
                obstacle = c.obstacle_weight / d_min
            total = (
                c.goal_weight * goal_cost(traj, goal)
                + c.speed_weight * (c.max_speed_mps - traj[-1, 3])
                + obstacle
            )
            if total < best_cost:
                best_cost = total
                best = (float(v), float(w))
    if best is None:
        return widest_cmd[0], widest_cmd[1], math.inf, False
    return best[0], best[1], best_cost, True
