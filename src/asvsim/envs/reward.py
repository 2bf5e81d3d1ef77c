"""Reward of the port-navigation task (paper eqs. 18-19) as small named, batched terms.

    r_t = w_progress (d_{t-1} - d_t) - time_penalty  [+ goal_reward at the final goal]
          [- collision_penalty on a collision]

d_t is the distance (m) to the active waypoint after the step; when a waypoint is reached the
tracking restarts at the distance to the next one (`advance_waypoints`), so switching targets gives
no jump. Each term is reported in `info` as `reward/<name>`.
"""

from __future__ import annotations

import numpy as np

from asvsim.envs.config import PortNavConfig

TERM_NAMES: tuple[str, ...] = ("progress", "time", "goal", "collision")


def progress(d_prev_m: np.ndarray, d_now_m: np.ndarray) -> np.ndarray:
    """Distance gained towards the active waypoint this step, m."""
    return np.asarray(d_prev_m, float) - np.asarray(d_now_m, float)


def reward_terms(
    cfg: PortNavConfig, d_prev_m: np.ndarray, d_now_m: np.ndarray, goal: np.ndarray, collided: np.ndarray
) -> dict[str, np.ndarray]:
    """Weighted terms (N,) each; their sum is the reward."""
    n = len(np.atleast_1d(d_now_m))
    return {
        "progress": cfg.progress_weight * progress(d_prev_m, d_now_m),
        "time": np.full(n, -cfg.time_penalty),
        "goal": np.where(goal, cfg.goal_reward, 0.0),
        "collision": np.where(collided, -cfg.collision_penalty, 0.0),
    }


def total(terms: dict[str, np.ndarray]) -> np.ndarray:
    """Sum of the terms (N,)."""
    return np.sum([terms[k] for k in TERM_NAMES], axis=0)


def advance_waypoints(
    pos_n: np.ndarray,
    waypoints_n: np.ndarray,
    counts: np.ndarray,
    index: np.ndarray,
    d_prev_m: np.ndarray,
    radius_m: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One step of waypoint tracking.

    Args:
        pos_n: (N, 2) vessel position after the step. waypoints_n: (N, W, 2). counts: (N,).
        index: (N,) active waypoint before the step. d_prev_m: (N,) its distance before the step.
        radius_m: reach radius.

    Returns:
        (d_now (N,) distance to the active waypoint used for the progress term, new index (N,),
        new d_prev (N,) for the next step, goal (N,) bool: the final waypoint was reached).
    """
    rows = np.arange(len(index))
    k = np.minimum(index, counts - 1)
    d_now = np.hypot(*(waypoints_n[rows, k] - pos_n).T)
    reached = d_now < radius_m
    new_index = index + reached.astype(index.dtype)
    goal = reached & (new_index >= counts)
    k2 = np.minimum(new_index, counts - 1)
    d_next = np.hypot(*(waypoints_n[rows, k2] - pos_n).T)
    new_prev = np.where(reached, d_next, d_now)
    return d_now, new_index, new_prev, goal
