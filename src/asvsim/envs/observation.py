"""Observation of the port-navigation task (paper eq. 17) as pure, batched functions.

Both `PortNavigationEnv` and `PortNavigationVectorEnv` build their observations here, so the two
agree by construction. Leading axis N = environments.

Layout (paper action space, 54 values; `A` = action size, 2 for "paper", 3 for the bow kinds):

=======  =====================  ======  ==========================================================
index    name                   unit    meaning
=======  =====================  ======  ==========================================================
0, 1     prev_wp_dx, prev_wp_dy  m      previous waypoint minus vessel position, world NED (x north,
                                        y east); the start point before the first waypoint
2        prev_wp_dist            m      distance to the previous waypoint
3, 4     wp_dx, wp_dy            m      active waypoint minus vessel position, world NED
5        wp_dist                 m      distance to the active waypoint
6, 7     next_wp_dx, next_wp_dy  m      the waypoint after it (the final goal repeats), world NED
8        next_wp_dist            m      distance to it
9        heading_error           rad    bearing of the active waypoint minus psi, in (-pi, pi]
10, 11   sin_psi, cos_psi        --     heading psi (clockwise from north)
12, 13   u, v                    m/s    body-frame velocity over ground (surge, sway)
14       u_dot                   m/s^2  body-frame surge acceleration (linear)
15       r_dot                   rad/s^2 yaw acceleration (angular)
16..     prev_action             --     the previous action (A values; zeros after reset)
16+A..   lidar_0 .. lidar_35     m      LiDAR planar ranges min-pooled into 36 sectors of 10 deg;
                                        sector j spans body azimuth [-180 + 10 j, -180 + 10 (j + 1))
                                        deg clockwise from the bow; no return = the range (1000 m)
=======  =====================  ======  ==========================================================

The paper names the groups (waypoints, heading, nu, nu_dot, previous action, 36 LiDAR sectors) and
a total of 54; with 2-D velocity and one linear plus one angular acceleration the groups add up to
54, which is the reading used here.
"""

from __future__ import annotations

import math

import numpy as np

from asvsim.dynamics.kinematics import wrap_angle

#: observation entries before the previous action.
N_KINEMATIC = 16

OBS_NAMES_KINEMATIC: tuple[str, ...] = (
    "prev_wp_dx", "prev_wp_dy", "prev_wp_dist", "wp_dx", "wp_dy", "wp_dist", "next_wp_dx", "next_wp_dy",
    "next_wp_dist", "heading_error", "sin_psi", "cos_psi", "u", "v", "u_dot", "r_dot",
)  # fmt: skip


def obs_size(action_size: int, sectors: int = 36) -> int:
    """Length of the observation vector."""
    return N_KINEMATIC + action_size + sectors


def obs_names(action_size: int, sectors: int = 36) -> tuple[str, ...]:
    """Name of every observation index (for docs, logs and tests)."""
    return (
        OBS_NAMES_KINEMATIC
        + tuple(f"prev_action_{k}" for k in range(action_size))
        + tuple(f"lidar_{j}" for j in range(sectors))
    )


def waypoint_triplet(
    waypoints_n: np.ndarray, counts: np.ndarray, index: np.ndarray, start_n: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(previous, active, next) waypoints (N, 2) each.

    Args:
        waypoints_n: (N, W, 2) waypoints, padded past `counts`, world NED, m.
        counts: (N,) number of waypoints of each environment.
        index: (N,) active waypoint (0-based); clipped to the last one after the goal.
        start_n: (N, 2) start position (the "previous" waypoint of the first one).
    """
    n = len(index)
    rows = np.arange(n)
    k = np.minimum(index, counts - 1)
    cur = waypoints_n[rows, k]
    prev = np.where((k > 0)[:, None], waypoints_n[rows, np.maximum(k - 1, 0)], start_n)
    nxt = waypoints_n[rows, np.minimum(k + 1, counts - 1)]
    return prev, cur, nxt


def port_observation(
    eta_n: np.ndarray,
    nu_b: np.ndarray,
    nu_dot_b: np.ndarray,
    prev_wp_n: np.ndarray,
    wp_n: np.ndarray,
    next_wp_n: np.ndarray,
    prev_action: np.ndarray,
    lidar_sectors_m: np.ndarray,
) -> np.ndarray:
    """The observation (N, 16 + A + S), float32, laid out as the module table.

    Args:
        eta_n: (N, 3) x_n, y_n (m), psi (rad). nu_b: (N, 3) u, v (m/s), r (rad/s).
        nu_dot_b: (N, 3) u_dot, v_dot (m/s^2), r_dot (rad/s^2).
        prev_wp_n, wp_n, next_wp_n: (N, 2) waypoints, world NED, m.
        prev_action: (N, A). lidar_sectors_m: (N, S) pooled ranges, m.
    """
    p = eta_n[:, :2]
    psi = eta_n[:, 2]
    parts = []
    for w in (prev_wp_n, wp_n, next_wp_n):
        d = w - p
        parts.append(d)
        parts.append(np.hypot(d[:, 0], d[:, 1])[:, None])
    d = wp_n - p
    err = wrap_angle(np.arctan2(d[:, 1], d[:, 0]) - psi)
    parts.append(np.stack([err, np.sin(psi), np.cos(psi)], axis=1))
    parts.append(nu_b[:, 0:2])
    parts.append(nu_dot_b[:, [0, 2]])
    parts.append(np.asarray(prev_action, dtype=float))
    parts.append(np.asarray(lidar_sectors_m, dtype=float))
    return np.concatenate(parts, axis=1).astype(np.float32)


def sector_index(
    azimuth_rad: np.ndarray, sectors: int, start_rad: float = -math.pi, span_rad: float = 2 * math.pi
) -> np.ndarray:
    """Sector (0..sectors-1) of each ray azimuth; the end of the span falls into the last sector."""
    j = np.floor((np.asarray(azimuth_rad, float) - start_rad) / (span_rad / sectors) + 1e-9).astype(np.int64)
    return np.clip(j, 0, sectors - 1)


def pool_sectors(ranges_m: np.ndarray, azimuth_rad: np.ndarray, sectors: int, max_range_m: float) -> np.ndarray:
    """Min-pool ray ranges (N, R) into (N, sectors) by azimuth; misses (inf) count as `max_range_m`.

    `azimuth_rad` (R,) is the body-frame azimuth of every ray, clockwise from the bow, in
    [-pi, pi]; rays must be ordered by non-decreasing sector (LiDAR scan order is).
    """
    r = np.minimum(np.asarray(ranges_m, dtype=float), max_range_m)
    j = sector_index(azimuth_rad, sectors)
    if np.any(np.diff(j) < 0):
        raise ValueError("pool_sectors: rays must be ordered by azimuth")
    starts = np.searchsorted(j, np.arange(sectors), side="left")
    if np.any(np.diff(np.r_[starts, r.shape[1]]) == 0):
        raise ValueError(f"pool_sectors: some of the {sectors} sectors hold no ray")
    return np.minimum.reduceat(r, starts, axis=1)
