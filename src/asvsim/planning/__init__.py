"""asvsim.planning: local planners and path-following metrics.

- :mod:`asvsim.planning.dwa`: the Dynamic Window Approach of the ASVSim paper (eq. 16, Table 4),
  vectorised over all candidates.
- :mod:`asvsim.planning.obstacle_map`: occupancy grids with a Euclidean distance transform.
- :mod:`asvsim.planning.channel`: the paper-like channel scenario (waypoints, banks, moored vessels).
"""

from asvsim.planning.dwa import DWAConfig, DWAPlanner, DWAResult, plan
from asvsim.planning.obstacle_map import ObstacleMap

__all__ = ["DWAConfig", "DWAPlanner", "DWAResult", "ObstacleMap", "plan"]
