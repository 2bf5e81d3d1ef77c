"""COLREG-reactive target ships in the world core: `asvsim.colreg.reactive_command` as a traffic policy.

`colreg_policy(params)` returns a `ReactivePolicy` (`asvsim.world.traffic`): the world core calls it
for each reactive guided ship at its control period with the ship's own record and every other
vessel's (own ships first); it converts them to `ShipTrack`s, asks `reactive_command` and keeps the
`ReactiveMemory` as the ship's policy memory. A ship with `ignores_rules` is never asked (the core
keeps its plan).
"""

from __future__ import annotations

import math
from typing import Any

from asvsim.colreg.params import ColregParams
from asvsim.colreg.reactive import ReactiveMemory, reactive_command
from asvsim.colreg.track import ShipTrack
from asvsim.world.traffic import ReactivePolicy, ShipRecord


def track_of(rec: ShipRecord) -> ShipTrack:
    """A world-core ship record as a `ShipTrack` (speeds below zero, e.g. backing, count as 0).

    The record's values are the core's (checked finite after every step) and floats already, so the
    track is built unchecked (`ShipTrack.trusted`); a non-finite or non-positive length still raises.
    """
    if not (rec.length > 0.0 and math.isfinite(rec.x_n + rec.y_n + rec.psi + rec.sog + rec.cog)):
        return ShipTrack(rec.x_n, rec.y_n, rec.psi, max(0.0, rec.sog), rec.cog, rec.length)  # raises, naming it
    return ShipTrack.trusted(rec.x_n, rec.y_n, rec.psi, max(0.0, rec.sog), rec.cog, float(rec.length))


def colreg_policy(params: ColregParams | None = None, min_speed_mps: float = 0.0) -> ReactivePolicy:
    """The reactive policy of a COLREG-abiding target ship (gives way by Rules 13-16, stands on by 17).

    `min_speed_mps`: the slowest speed (m/s) it slackens to when a turn alone does not clear (its model's
    steady minimum, `harness.min_steady_speed`).
    """
    p = params if params is not None else ColregParams()

    def policy(me: ShipRecord, others: tuple[ShipRecord, ...], memory: Any) -> tuple[tuple[float, float] | None, Any]:
        mem = memory if isinstance(memory, ReactiveMemory) else ReactiveMemory()
        command, mem = reactive_command(track_of(me), {o.name: track_of(o) for o in others}, mem, p, min_speed_mps)
        return command, mem

    return policy
