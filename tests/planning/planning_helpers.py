"""Helpers of the planning tests (a module with a unique name, so that test files can import it)."""

from __future__ import annotations

import numpy as np

from asvsim.planning.channel import ChannelScenario, default_channel
from asvsim.planning.obstacle_map import ObstacleMap

__all__ = ["ChannelScenario", "default_channel", "radar_like_map"]


def radar_like_map(points: np.ndarray, center: np.ndarray, range_m: float, res: float = 0.5) -> ObstacleMap:
    """Boundary points within ``range_m`` of ``center``, on a square grid around it (what a radar sees)."""
    near = points[np.hypot(points[:, 0] - center[0], points[:, 1] - center[1]) < range_m]
    bounds = (center[0] - range_m, center[0] + range_m, center[1] - range_m, center[1] + range_m)
    return ObstacleMap.from_points(near, res, bounds_n=bounds)
