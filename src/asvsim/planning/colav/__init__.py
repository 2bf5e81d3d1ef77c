"""Collision-avoidance (COLAV) planners for encounters with moving ships, one interface for all.

Each planner sees the own ship and the targets as `asvsim.colreg.track.ShipTrack`s and returns a
`ColavCommand` (course, speed) for the own ship's autopilot:

- "none" (`StraightPlanner`): no avoidance, straight to the goal;
- "vo" (`VelocityObstaclePlanner`): velocity obstacles with COLREG constraints (Kuwata et al. 2014);
- "sbmpc" (`SBMPCPlanner`): scenario-based MPC (Johansen et al. 2016);
- "dwa" (`ColregDWAPlanner`): the paper's DWA with moving targets and COLREG terms;
- "mppi" (`ColregMPPIPlanner`): MPPI over the DWA's motion model with COLREG terms (seeded).

`make_planner(name, cruise_speed_mps)` builds one by name (`seed`: the sampling planners' generator).
"""

from __future__ import annotations

from asvsim.colreg.params import ColregParams
from asvsim.planning.colav.base import ColavCommand, ColavPlanner
from asvsim.planning.colav.dwa_colreg import ColregDWAConfig, ColregDWAPlanner
from asvsim.planning.colav.mppi_colreg import ColregMPPIConfig, ColregMPPIPlanner, Seed
from asvsim.planning.colav.sbmpc import SBMPCConfig, SBMPCPlanner
from asvsim.planning.colav.straight import StraightPlanner
from asvsim.planning.colav.vo import VelocityObstaclePlanner, VOConfig

#: planner names, the COLREG-aware default first.
PLANNERS = ("dwa", "sbmpc", "vo", "mppi", "none")


def make_planner(
    name: str, cruise_speed_mps: float, params: ColregParams | None = None, min_speed_mps: float = 0.0,
    seed: Seed = 0,
) -> ColavPlanner:
    """The planner `name` (one of `PLANNERS`) for an own ship cruising at `cruise_speed_mps` (m/s).

    `min_speed_mps`: the slowest speed the own ship's model sails steadily at (the planners never ask
    for less; the Mariner's is half its service speed). `seed` (an int or a sequence of ints for
    `numpy.random.default_rng`) seeds the sampling of "mppi"; the other planners are deterministic.
    """
    p = params if params is not None else ColregParams()
    if name == "none":
        return StraightPlanner(cruise_speed_mps)
    if name == "vo":
        return VelocityObstaclePlanner(VOConfig(cruise_speed_mps, min_speed_mps), p)
    if name == "sbmpc":
        return SBMPCPlanner(SBMPCConfig(cruise_speed_mps, min_speed_mps), p)
    if name == "dwa":
        return ColregDWAPlanner(ColregDWAConfig(cruise_speed_mps, min_speed_mps), p)
    if name == "mppi":
        return ColregMPPIPlanner(ColregMPPIConfig(cruise_speed_mps, min_speed_mps), p, seed=seed)
    raise ValueError(f"planner must be one of {', '.join(PLANNERS)}; got {name!r}")


__all__ = [
    "PLANNERS",
    "ColavCommand",
    "ColavPlanner",
    "ColregDWAConfig",
    "ColregDWAPlanner",
    "ColregMPPIConfig",
    "ColregMPPIPlanner",
    "SBMPCConfig",
    "SBMPCPlanner",
    "StraightPlanner",
    "VOConfig",
    "VelocityObstaclePlanner",
    "make_planner",
]
