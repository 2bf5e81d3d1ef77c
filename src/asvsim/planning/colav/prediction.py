"""Predictions for COLAV planners: own ship under a course/speed change, targets at constant velocity.

`predict_own`: the own ship turns from its course over ground towards the new course at a bounded
rate (`turn_rate_rad_s`) and takes the new speed at once. `predict_turn_and_hold`: a grid of speed
x heading-change commands, the speed changing at a bounded rate and the turn rate that of a turning
radius, slower near the ship's slowest steady speed (`steerage`). Targets keep their velocity
(`predict_targets`). Frames world NED, m, s, rad.
"""

from __future__ import annotations

import numpy as np

from asvsim.colreg.track import ShipTrack


def predict_own(
    own: ShipTrack, courses: np.ndarray, speeds: np.ndarray, times_s: np.ndarray, turn_rate_rad_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Positions (C, N, 2) m and velocities (C, N, 2) m/s of C candidates at the N times (s, from now).

    Args:
        own: the own ship now.
        courses: (C,) commanded course of each candidate, rad (NED, clockwise from north).
        speeds: (C,) commanded speed, m/s.
        times_s: (N,) increasing prediction times > 0, s.
        turn_rate_rad_s: largest course rate, rad/s (> 0).
    """
    delta = np.angle(np.exp(1j * (np.asarray(courses) - own.cog)))  # wrapped to (-pi, pi]
    t = np.asarray(times_s)
    chi = own.cog + np.clip(delta[:, None], -turn_rate_rad_s * t[None, :], turn_rate_rad_s * t[None, :])
    vel = np.asarray(speeds)[:, None, None] * np.stack([np.cos(chi), np.sin(chi)], axis=-1)
    dt = np.diff(np.concatenate([[0.0], t]))
    pos = own.position + np.cumsum(vel * dt[None, :, None], axis=1)
    return pos, vel


def predict_targets(p: np.ndarray, v: np.ndarray, times_s: np.ndarray) -> np.ndarray:
    """Positions (T, N, 2) m of T targets (positions p (T, 2) m, velocities v (T, 2) m/s) at N times."""
    return p[:, None, :] + v[:, None, :] * np.asarray(times_s)[None, :, None]


def steerage(speeds_mps: np.ndarray, min_speed_mps: float, margin: float) -> np.ndarray:
    """Share (0..1) of the full turn rate a ship keeps at these speeds (m/s), near its slowest steady speed.

    1 at or above (1 + margin) x min_speed_mps, falling linearly to 0 at min_speed_mps (all 1 when
    min_speed_mps is 0). The Mariner model loses steerage there: at half its service speed (its
    slowest steady speed) a full-rudder turn stalls and drifts back (`planning.colav.dwa_colreg`
    gives the measurements, which margin 0.4 fits).
    """
    v = np.asarray(speeds_mps, float)
    if min_speed_mps <= 0.0:
        return np.ones_like(v)
    return np.clip((v - min_speed_mps) / (margin * min_speed_mps), 0.0, 1.0)


def predict_turn_and_hold(
    own: ShipTrack,
    speeds_mps: np.ndarray,
    course_changes_rad: np.ndarray,
    times_s: np.ndarray,
    radius_m: float,
    speed_time_s: float,
    min_speed_mps: float = 0.0,
    steerage_margin: float = 0.4,
    yaw_rate_rad_s: float = 0.0,
    yaw_time_s: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What an autopilot does with a new course and speed: turn at the ship's rate, then hold the course.

    Candidate (i, j) commands speed `speeds_mps[i]` and heading psi + `course_changes_rad[j]`. The
    speed goes from own.sog towards the commanded one with the time constant `speed_time_s`; the yaw rate goes from
    `yaw_rate_rad_s` (now) towards the ship's rate in the commanded direction with the time constant
    `yaw_time_s` (0: at once), that rate being the one of a turn of `radius_m` at the present speed
    times `steerage` (less near `min_speed_mps`); the heading stops at the commanded one and holds it.
    Positions follow the heading (no sideslip).

    Args:
        own: the own ship now (heading psi, speed sog, position).
        speeds_mps: (V,) commanded speeds, m/s. course_changes_rad: (W,) commanded heading changes, rad
            (> 0 to starboard). times_s: (K,) equally spaced prediction times > 0, s.
        radius_m: turning radius, m (> 0). speed_time_s: time constant of the speed response, s (> 0).
        min_speed_mps, steerage_margin: see `steerage`.
        yaw_rate_rad_s: the present yaw rate, rad/s (> 0 to starboard). yaw_time_s: s (>= 0).

    Returns:
        x_n, y_n (V, W, K) positions, m; psi (V, W, K) headings, rad (world NED).
    """
    t = np.asarray(times_s, float)
    dt = float(t[0])
    v_cmd = np.asarray(speeds_mps, float)[:, None]
    v = v_cmd + (own.sog - v_cmd) * np.exp(-(t - 0.5 * dt) / speed_time_s)[None, :]  # (V, K), mid-step
    rate = (v / radius_m * steerage(v, min_speed_mps, steerage_margin))[:, None, :]  # (V, 1, K)
    delta = np.asarray(course_changes_rad, float)[None, :, None]  # (1, W, 1)
    target = np.sign(delta) * rate
    if yaw_time_s > 0.0:  # first-order yaw response: r = target + (r0 - target) exp(-t / T), mid-step
        target = target + (yaw_rate_rad_s - target) * np.exp(-(t - 0.5 * dt) / yaw_time_s)[None, None, :]
    turned = np.cumsum(target * dt, axis=-1)  # (V, W, K) heading change by each time, before it stops
    psi = own.psi + np.where(delta >= 0.0, np.minimum(turned, delta), np.maximum(turned, delta))
    step = (v * dt)[:, None, :]
    x_n = own.x_n + np.cumsum(step * np.cos(psi), axis=-1)
    y_n = own.y_n + np.cumsum(step * np.sin(psi), axis=-1)
    return x_n, y_n, psi
