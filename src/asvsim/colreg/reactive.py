"""The decision of a COLREG-reactive target ship: give way by Rules 13-16, stand on by Rule 17 (pure).

    command, memory = reactive_command(me, others, memory, params)

Call it once per control period for each reactive ship, passing back the `memory` it returned last time
(start with `ReactiveMemory()`); nothing is kept anywhere else, so many ships (and many worlds) can share
the function. Inputs are `ShipTrack`s (world NED, SI); `others` are the other ships (the own ship included),
either a mapping {key: ShipTrack} or a sequence (keys 0, 1, ...): keep the keys stable between calls.

Returns `command`: None (follow the ship's plan: waypoints or constant course) or (course_rad, speed_mps),
the course over ground (rad, clockwise from north, wrapped to (-pi, pi]) and speed (m/s) to steer and hold;
and the new memory.

Behaviour (`params` are scaled per pair with `ColregParams.for_pair`; encounters as `classify`):
- Give way: when some other ship puts `me` in a give-way role (head-on, overtaking, crossing with the other
  on the starboard side; Rules 13-15), `me` turns to starboard from its course at that moment by the
  smallest change in [delta_course_app (30 deg, readily apparent, Rule 8), give_way_max_course_change]
  (steps of give_way_step) whose predicted CPA with every ship it gives way to is at least r_pref (or
  lies behind), keeps its speed (Rule 16: early and substantial action), and holds that course. When no
  turn up to give_way_max_course_change clears at its speed, it also slackens speed (Rule 8(e)) by the
  readily apparent change (`scores.apparent_speed_change`: min(delta_speed_app, delta_speed_red_app x
  speed), not below `min_speed_mps`, the slowest speed its model sails steadily) and takes the smallest
  turn that clears at that speed (the largest turn if none does).
- Stand on (Rule 17): otherwise it keeps to its plan (None), except that when a ship it stands on for
  has come within r_colregs_4 (stage 4) with a predicted CPA below r_min, it acts on its own (Rule 17(b))
  with the same starboard turn (never to port, Rule 17(c)).
- Resume: the held course is kept until every ship it gives way to has passed (TCPA <= 0, the range
  opening) and is farther than r_pref, or is out of the stage-2 range or gone; then it returns None and an
  empty memory. A new give-way encounter while holding may enlarge the turn, never reduce it.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from asvsim.colreg.classify import Encounter, sector
from asvsim.colreg.geometry import cpa_tcpa, wrap_2pi, wrap_pi
from asvsim.colreg.params import ColregParams
from asvsim.colreg.scores import apparent_speed_change
from asvsim.colreg.track import ShipTrack

Command = tuple[float, float] | None


@dataclass(frozen=True)
class ReactiveMemory:
    """What a reactive ship remembers between calls (immutable; `reactive_command` returns a new one).

    Attributes:
        giving_way_to: keys of the ships it is giving way to (empty: following its plan).
        base_course_rad: its course over ground when it began to give way (rad).
        course_rad: the course it holds while giving way (rad, wrapped to (-pi, pi]).
        speed_mps: the speed it holds while giving way (m/s).
    """

    giving_way_to: tuple[Hashable, ...] = ()
    base_course_rad: float = 0.0
    course_rad: float = 0.0
    speed_mps: float = 0.0

    @property
    def active(self) -> bool:
        """True while giving way."""
        return bool(self.giving_way_to)


def _turn(me: ShipTrack, base: float, pos: NDArray[np.float64], vel: NDArray[np.float64],
          r_pref: NDArray[np.float64], params: ColregParams, speed: float) -> float | None:
    """Smallest starboard course change (rad) from `base` that clears every ship given, sailing at `speed`.

    Ships are rows of pos, vel; `speed` in m/s. None when no change up to give_way_max_course_change does.
    """
    n = int(math.floor((params.give_way_max_course_change_rad - params.delta_course_app_rad)
                       / params.give_way_step_rad + 1e-9)) + 1
    for i in range(max(n, 1)):
        delta = params.delta_course_app_rad + i * params.give_way_step_rad
        course = base + delta
        v_me = np.array([speed * math.cos(course), speed * math.sin(course)])
        cpa, tcpa = cpa_tcpa(me.position, v_me, pos, vel)
        if np.all((tcpa <= 0.0) | (cpa >= r_pref)):
            return delta
    return None


def _manoeuvre(me: ShipTrack, base: float, speed: float, pos: NDArray[np.float64], vel: NDArray[np.float64],
               r_pref: NDArray[np.float64], params: ColregParams, min_speed: float) -> tuple[float, float]:
    """(course change, speed): the smallest clearing turn at `speed`, else with an apparent speed reduction."""
    delta = _turn(me, base, pos, vel, r_pref, params, speed)
    if delta is not None:
        return delta, speed
    slow = max(min_speed, speed - apparent_speed_change(speed, params))
    if slow < speed:
        delta = _turn(me, base, pos, vel, r_pref, params, slow)
        return (params.give_way_max_course_change_rad if delta is None else delta), slow
    return params.give_way_max_course_change_rad, speed


def reactive_command(
    me: ShipTrack,
    others: Mapping[Hashable, ShipTrack] | Sequence[ShipTrack],
    memory: ReactiveMemory,
    params: ColregParams,
    min_speed_mps: float = 0.0,
) -> tuple[Command, ReactiveMemory]:
    """The reactive ship's command and its new memory (see the module docstring).

    `min_speed_mps`: the slowest speed (m/s, >= 0) the ship may slacken to (its model's steady minimum).
    """
    if not isinstance(me, ShipTrack):
        raise ValueError(f"me must be a ShipTrack, got {type(me).__name__}")
    if not isinstance(memory, ReactiveMemory):
        raise ValueError(f"memory must be a ReactiveMemory, got {type(memory).__name__}")
    if not isinstance(params, ColregParams):
        raise ValueError(f"params must be a ColregParams, got {type(params).__name__}")
    if not (isinstance(min_speed_mps, (int, float)) and 0.0 <= min_speed_mps < math.inf):
        raise ValueError(f"min_speed_mps must be a finite speed >= 0 (m/s), got {min_speed_mps!r}")
    named: dict[Hashable, ShipTrack] = (dict(others) if isinstance(others, Mapping)
                                        else {i: tr for i, tr in enumerate(others)})
    for key, tr in named.items():
        if not isinstance(tr, ShipTrack):
            raise ValueError(f"others[{key!r}] must be a ShipTrack, got {type(tr).__name__}")
    if not named:
        return None, ReactiveMemory()
    keys = list(named)
    pair = [params.for_pair(me.length_m, named[k].length_m) for k in keys]
    pos = np.array([[named[k].x_n, named[k].y_n] for k in keys])
    vel = np.array([named[k].velocity for k in keys])
    psi = np.array([named[k].psi for k in keys])
    r2 = np.array([p.r_colregs_2_m for p in pair])
    r4 = np.array([p.r_colregs_4_m for p in pair])
    r_pref = np.array([p.r_pref_m for p in pair])
    r_min = np.array([p.r_min_m for p in pair])
    r_risk = np.array([p.r_risk_m for p in pair])
    d = pos - me.position
    rng = np.hypot(d[:, 0], d[:, 1])
    bearing = np.arctan2(d[:, 1], d[:, 0])
    beta = wrap_2pi(bearing - me.psi)
    alpha = wrap_2pi(bearing + math.pi - psi)
    cpa, tcpa = cpa_tcpa(me.position, me.velocity, pos, vel)
    gate = (rng <= r2) & (tcpa > 0.0) & (cpa < r_risk)
    roles = np.where(gate, sector(beta, alpha, params), int(Encounter.SAFE))
    give_way = (roles == Encounter.HEAD_ON) | (roles == Encounter.OVERTAKING) | (roles == Encounter.CROSSING_GIVE_WAY)
    stand_on = (roles == Encounter.OVERTAKEN) | (roles == Encounter.CROSSING_STAND_ON)
    last_resort = stand_on & (rng <= r4) & (cpa < r_min)
    must = give_way | last_resort
    index = {k: i for i, k in enumerate(keys)}

    if memory.active:
        kept = []
        for k in memory.giving_way_to:
            i = index.get(k)
            if i is None or rng[i] > r2[i] or (tcpa[i] <= 0.0 and rng[i] > r_pref[i]):
                continue
            kept.append(k)
        new = [k for k in keys if must[index[k]] and k not in kept]
        if not kept and not new:
            return None, ReactiveMemory()
        base = memory.base_course_rad
        delta = float(wrap_pi(memory.course_rad - base))
        speed = memory.speed_mps
        if new:
            rows = [index[k] for k in (*kept, *new)]
            d_new, s_new = _manoeuvre(me, base, speed, pos[rows], vel[rows], r_pref[rows], params, min_speed_mps)
            delta, speed = max(delta, d_new), min(speed, s_new)
        course = float(wrap_pi(base + delta))
        held = ReactiveMemory(tuple(kept + new), base, course, speed)
        return (course, speed), held

    if not np.any(must):
        return None, memory
    acting = np.flatnonzero(must)
    base = me.cog
    delta, speed = _manoeuvre(me, base, me.sog, pos[acting], vel[acting], r_pref[acting], params, min_speed_mps)
    course = float(wrap_pi(base + delta))
    return (course, speed), ReactiveMemory(tuple(keys[i] for i in acting), base, course, speed)
