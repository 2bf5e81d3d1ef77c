"""Own ship's role towards each target, as a COLAV planner keeps it between plans.

A role is classified (`asvsim.colreg.classify`) when the encounter starts and kept until it ends
(the CPA has passed, TCPA <= 0, or the target left the stage-2 range): a give-way ship that turns
away changes the geometry, and re-classifying every plan would let its own manoeuvre change its
duty. Targets are identified by their index in the list the harness passes (stable in an episode). The
own course over ground when the role was assigned is kept too (`start_course`): course changes are
judged against it (port or starboard, readily apparent or not), as the rule monitor judges them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from asvsim.colreg.classify import Encounter, classify_tracks
from asvsim.colreg.geometry import cpa_tcpa, pair_cpa_tcpa
from asvsim.colreg.params import ColregParams
from asvsim.colreg.track import ShipTrack, relative_velocity


@dataclass
class RoleMemory:
    """Per-target roles of one own ship (index -> `Encounter`); `update` each plan."""

    params: ColregParams = field(default_factory=ColregParams)
    roles: dict[int, Encounter] = field(default_factory=dict)
    start_course: dict[int, float] = field(default_factory=dict)

    def reset(self) -> None:
        """Forget every role."""
        self.roles.clear()
        self.start_course.clear()

    def in_range(self, own: ShipTrack, target: ShipTrack) -> bool:
        """The target is inside the pair's stage-2 range, where the rules apply (beyond it planners ignore it)."""
        return math.hypot(target.x_n - own.x_n, target.y_n - own.y_n) <= self.pair_params(own, target).r_colregs_2_m

    def pair_params(self, own: ShipTrack, target: ShipTrack) -> ColregParams:
        """The thresholds of this pair (scaled to the longer ship)."""
        return self.params.for_pair(own.length_m, target.length_m)

    def update(self, own: ShipTrack, targets: Sequence[ShipTrack]) -> list[Encounter]:
        """The role towards each target now (new encounters classified, ended ones cleared)."""
        out: list[Encounter] = []
        for i, tgt in enumerate(targets):
            p = self.pair_params(own, tgt)
            dx, dy = tgt.x_n - own.x_n, tgt.y_n - own.y_n
            role = self.roles.get(i, Encounter.SAFE)
            if role is not Encounter.SAFE and (math.hypot(dx, dy) > p.r_colregs_2_m
                                               or pair_cpa_tcpa(dx, dy, *relative_velocity(own, tgt))[1] <= 0.0):
                role = Encounter.SAFE  # the encounter ended: TCPA passed or out of the stage-2 range
            if role is Encounter.SAFE:
                role = classify_tracks(own, tgt, p)
                self.start_course[i] = own.cog
            self.roles[i] = role
            out.append(role)
        return out


def stand_on_may_act(own: ShipTrack, target: ShipTrack, params: ColregParams, turn_radius_lengths: float = 3.0) -> bool:
    """Rule 17(a)(ii)/(b): may the stand-on ship act now?

    Yes inside the stage-4 range (r_colregs_4); inside the stage-3 range (r_colregs_3, where the give-way
    ship should have acted) when the predicted CPA is still below r_min (Rule 17(a)(ii): it is apparent
    that the give-way ship is not acting); and earlier by the distance the ranges close while own
    ship turns 90 degrees (turning radius `turn_radius_lengths` ship lengths): a ship standing on
    against a give-way ship that does not act must still have room to avoid the collision by her own
    action (Rule 17(b)).
    """
    dx, dy = target.x_n - own.x_n, target.y_n - own.y_n
    rng = math.hypot(dx, dy)
    if rng <= params.r_colregs_4_m:
        return True
    if rng <= params.r_colregs_3_m:  # stage 3: the give-way ship should have acted by now (Rule 17(a)(ii))
        cpa, tcpa = cpa_tcpa(own.position, own.velocity, target.position, target.velocity)
        if float(tcpa) > 0.0 and float(cpa) < params.r_min_m:
            return True
    wx = target.sog * math.cos(target.cog) - own.sog * math.cos(own.cog)
    wy = target.sog * math.sin(target.cog) - own.sog * math.sin(own.cog)
    closing = max(0.0, -(dx * wx + dy * wy) / rng)
    turn_time = (math.pi / 2) * turn_radius_lengths * own.length_m / max(own.sog, 0.1)
    return rng <= params.r_colregs_4_m + closing * turn_time
