"""Froude scaling of encounter cases by ship length, to run sea-going suites with other own ships.

The suites are defined for sea-going ships (nautical miles, knots): trafficgen for a 122 m ferry,
Imazu for the 160.93 m Mariner. `scale_case(case, own_vessel)` maps a case onto the own vessel
`own_vessel` (a name of `asvsim.vessels.list_vessels()`, e.g. "mariner" or "milliampere") with
Froude similarity at the length ratio

    lambda = L_own_vessel / L_case_own_ship

- lengths x lambda: every position, route, goal, designed CPA, generic hull length and beam, the open
  water margin and the channel geometry (segment length, width, branch length, depth);
- speeds x sqrt(lambda) (the Froude number U / sqrt(g L) is kept);
- times x sqrt(lambda): designed TCPA and the suggested duration;
- angles unchanged: headings, relative bearings, aspect; hence the encounter types.
Targets that used the case's own vessel model get `own_vessel` too; other targets become generic hulls
of the scaled size. The scale is recorded in `case.scale` (`factor` multiplies up over repeated
scalings, relative to the source definition; `vessel` names the own vessel). The geodetic origin is
kept (the scaled case is a model of the original, not the same water).
"""

from __future__ import annotations

import math

from asvsim.encounters.cases import CaseScale, EncounterCase, ShipSpec, WorldSpec
from asvsim.vessels import get_vessel, list_vessels


def length_factor(case: EncounterCase, own_vessel: str) -> float:
    """Lambda = length of `own_vessel` / length of the case's own ship (both m)."""
    if own_vessel not in list_vessels():
        raise ValueError(f"own_vessel: must be one of {list_vessels()}, got {own_vessel!r}")
    assert case.own.length_m is not None  # set by ShipSpec validation
    return get_vessel(own_vessel).length_m / case.own.length_m


def _scale_ship(ship: ShipSpec, lam: float, vessel: str | None) -> ShipSpec:
    s = math.sqrt(lam)
    route = tuple((x * lam, y * lam) for x, y in ship.route_n)
    common = {
        "name": ship.name, "x_n": ship.x_n * lam, "y_n": ship.y_n * lam, "psi": ship.psi,
        "speed_mps": ship.speed_mps * s, "route_n": route, "behaviour": ship.behaviour,
        "ignores_rules": ship.ignores_rules,
    }  # fmt: skip
    if vessel is not None:
        return ShipSpec(vessel=vessel, **common)  # type: ignore[arg-type]
    assert ship.length_m is not None and ship.beam_m is not None
    return ShipSpec(length_m=ship.length_m * lam, beam_m=ship.beam_m * lam, **common)  # type: ignore[arg-type]


def _scale_world(world: WorldSpec, lam: float) -> WorldSpec:
    return WorldSpec(
        kind=world.kind, margin_m=world.margin_m * lam, seed=world.seed, segments=world.segments,
        segment_length_m=world.segment_length_m * lam, width_m=world.width_m * lam, angle_deg=world.angle_deg,
        depth_m=world.depth_m * lam, branch_at=world.branch_at, branch_length_m=world.branch_length_m * lam,
        scenario=world.scenario,
    )  # fmt: skip


def scale_case(case: EncounterCase, own_vessel: str) -> EncounterCase:
    """The case Froude-scaled onto the own vessel `own_vessel` (see the module docstring)."""
    lam = length_factor(case, own_vessel)
    s = math.sqrt(lam)
    own = _scale_ship(case.own, lam, own_vessel)
    targets = tuple(
        _scale_ship(t, lam, own_vessel if t.vessel is not None and t.vessel == case.own.vessel else None)
        for t in case.targets
    )
    return case.replace(
        own=own,
        goal_n=(case.goal_n[0] * lam, case.goal_n[1] * lam),
        targets=targets,
        cpa_m=tuple(None if c is None else c * lam for c in case.cpa_m),
        tcpa_s=tuple(None if t is None else t * s for t in case.tcpa_s),
        scale=CaseScale(case.scale.reference_length_m, case.scale.factor * lam, own_vessel),
        duration_s=case.duration_s * s,
        world=_scale_world(case.world, lam),
    )
