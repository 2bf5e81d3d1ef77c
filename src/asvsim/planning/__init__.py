"""asvsim.planning: local planners, path-following metrics and the paper's channel experiment.

- :mod:`~asvsim.planning.dwa`: the Dynamic Window Approach of the ASVSim paper (eq. 16, Table 4),
  vectorised over all candidates (``plan``, ``DWAConfig``, ``DWAPlanner``).
- :mod:`~asvsim.planning.obstacle_map`: occupancy grids with a Euclidean distance transform.
- :mod:`~asvsim.planning.model_prediction`: DWA candidates predicted with the vessel dynamics.
- :mod:`~asvsim.planning.control`: (v, omega) -> azimuth-thruster commands (feed-forward + PI,
  minimum-norm allocation).
- :mod:`~asvsim.planning.mppi`: Model Predictive Path Integral planner over the vessel dynamics.
- :mod:`~asvsim.planning.metrics`: Lekkas & Fossen (2014) cross-track, along-track, heading errors.
- :mod:`~asvsim.planning.channel`: the paper-like channel (waypoints, banks, moored vessels).
- :mod:`~asvsim.planning.experiment` / :mod:`~asvsim.planning.outputs`: the closed-loop channel run in
  the Simulator with the radar obstacle map, and its figures and JSON summary
  (``asvsim run channel-dwa``, ``asvsim run channel-mppi``).
- :mod:`~asvsim.cli.bench.dwa`: ``asvsim bench dwa``.

Only the light modules are imported here; the experiment, MPPI and controller load on first use.
"""

from asvsim.planning.dwa import DWAConfig, DWAPlanner, DWAResult, plan
from asvsim.planning.metrics import PathErrors, circle_errors, segment_errors, waypoint_errors
from asvsim.planning.obstacle_map import ObstacleMap

__all__ = [
    "DWAConfig",
    "DWAPlanner",
    "DWAResult",
    "ObstacleMap",
    "PathErrors",
    "circle_errors",
    "plan",
    "segment_errors",
    "waypoint_errors",
]
