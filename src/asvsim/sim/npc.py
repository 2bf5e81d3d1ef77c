"""Model-driven traffic in the world core: model NPCs and guided target ships.

Model NPCs (`motion="model"`): `build_model_npcs` groups them by vessel type, each group
[x (n, S), thrust (n, K), angle (n, K), names] under constant commands (`WorldCore.npc[b]`);
`npc_env` gives their disturbances (the world's NPC disturbances and its depth under each hull).

Guided target ships: guidance + autopilot + a vessel model per traffic object.

A `TrafficObject` with `motion="guided"` is a registry vessel model (its `model_type`) that the core
integrates like a model NPC, but with commands from an autopilot (`asvsim.dynamics.autopilot`)
towards the course and speed of its guidance (`asvsim.world.guidance`): constant course, LOS along
its route, or a reactive policy's override (see `asvsim.world.traffic`).

Control period: `GUIDED_CONTROL_DT_S` (0.1 s, rounded to a whole number of physics steps, at least
one). At every physics step k of a world with k % every == 0 — before anything of that step is
integrated, so every ship is seen at the same instant — the core evaluates guidance, the reactive
policies and the autopilot for all guided ships of the world and holds the commands until the next
update. The schedule follows the world's step counter, so a restored snapshot replays exactly.

State per world (`GuidedGroup`, one per vessel type): the model states, the held commands, the
autopilot memory, the LOS segment index and each ship's policy memory. Worlds with guided ships
step one physics step at a time (as worlds with model NPCs do), so `step(n)` equals n single steps.

Ships a policy sees (`ShipRecord`): the world's own vessels first (slot order), then every traffic
vessel (buoys left out) at its pose now; speed and course over ground from the body velocity
(the Mariner's surge through the water, U0 + u).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from asvsim.dynamics import Disturbances, VesselDynamics
from asvsim.dynamics.autopilot import (
    AutopilotGains,
    SteeringLayout,
    autopilot_commands,
    default_gains,
    steady_propulsion,
)
from asvsim.dynamics.limits import MAX_VESSEL_SPEED_MPS
from asvsim.dynamics.shallow_water import MAX_DRAFT_DEPTH_RATIO
from asvsim.world.guidance import los_course
from asvsim.world.scene import SemanticClass
from asvsim.world.traffic import ShipRecord, TrafficObject

if TYPE_CHECKING:
    from asvsim.sim.core import WorldCore

#: period of the guided ships' guidance and autopilot updates, s (commands held in between).
GUIDED_CONTROL_DT_S = 0.1


def build_model_npcs(core: WorldCore, b: int) -> dict[str, list]:
    """World b's model NPC groups from its traffic plan; NPCs already present (by name) keep their state."""
    old = {name: (g[0], row) for g in core.npc[b].values() for row, name in enumerate(g[3])}
    groups: dict[str, list] = {}
    for o in core.traffic[b]:
        if o.motion != "model":
            continue
        dyn = core.npc_dynamics(o.model_type)
        if o.name in old and old[o.name][0].shape[1] == dyn.state_size:
            x = old[o.name][0][old[o.name][1]].copy()
        else:
            x = dyn.initial_state(1, eta_n=o.eta0_n, nu_b=np.array([o.speed_mps, 0.0, 0.0]))[0]
        groups.setdefault(o.model_type, []).append((o.name, x, o.model_thrust))
    npcs: dict[str, list] = {}
    for vtype, items in groups.items():
        K = core.npc_dynamics(vtype).n_thrusters
        x = np.array([it[1] for it in items])
        thrust = np.array([[it[2]] * K for it in items], dtype=float)
        npcs[vtype] = [x, thrust, np.full_like(thrust, 0.5), [it[0] for it in items]]
    return npcs


def npc_env(core: WorldCore, b: int, dyn: VesselDynamics, x: np.ndarray, key: str = "") -> Disturbances:
    """Disturbances of traffic models at states x (n, S) in world b (its NPC loads, the depth under each).

    In a world of constant depth the value depends only on the loads and n: it is kept per (world,
    `key`) in `core.npc_env_cache` and reused while they stay the same (so `VesselDynamics` also
    reuses its packed form), the same values as building it anew.
    """
    d = core.npc_dist[b]
    w = core.worlds[b]
    assert w is not None
    if w.const_depth is not None:
        tag = (w, dyn, d, len(x))
        hit = core.npc_env_cache.get((b, key))
        if hit is not None and hit[0] == tag:
            return hit[1]
    depth = np.maximum(w.scene.depth_at(x[:, 0:2]), dyn.params.draft_m / MAX_DRAFT_DEPTH_RATIO)
    env = Disturbances(
        current_speed=d[0], current_dir=d[1], wind_speed=d[2], wind_dir=d[3], wind_force=d[4],
        wind_force_dir=d[5], depth=depth,
    )  # fmt: skip
    if w.const_depth is not None:
        core.npc_env_cache[(b, key)] = ((w, dyn, d, len(x)), env)
    return env


@dataclass(eq=False)
class GuidedGroup:
    """The guided ships of one vessel type in one world (arrays over its n ships).

    Attributes:
        vtype: registry name. names, objs: the ships' names and plans.
        x: (n, S) model states. thrust, angle: (n, K) commands in force.
        ctrl: (n, 2) autopilot memory. segment: (n,) LOS segment index.
        route: (n, M, 2) routes (eta0 then waypoints_n, padded). n_points: (n,) points per route.
        memory: per-ship policy memory (opaque, None at the start).
        course0, speed0: (n,) the plans' constant course (rad) and speed (m/s).
        on_route: (n,) ships that follow their route by LOS. look, acc: (n,) their lookahead and
            acceptance radius, m. reactive: rows whose policy is called.
    """

    vtype: str
    names: list[str]
    objs: list[TrafficObject]
    x: np.ndarray
    thrust: np.ndarray
    angle: np.ndarray
    ctrl: np.ndarray
    segment: np.ndarray
    route: np.ndarray
    n_points: np.ndarray
    memory: list[Any] = field(default_factory=list)
    course0: np.ndarray = field(init=False)
    speed0: np.ndarray = field(init=False)
    on_route: np.ndarray = field(init=False)
    look: np.ndarray = field(init=False)
    acc: np.ndarray = field(init=False)
    reactive: list[int] = field(init=False)

    def __post_init__(self) -> None:
        objs = self.objs
        self.course0 = np.array([math.remainder(float(o.eta0_n[2]), 2 * math.pi) for o in objs])
        self.speed0 = np.array([float(o.speed_mps) for o in objs])
        self.on_route = np.array([len(o.waypoints_n) > 0 and o.behaviour != "constant" for o in objs])
        self.look = np.array([o.lookahead for o in objs])[self.on_route]
        self.acc = np.array([o.acceptance for o in objs])[self.on_route]
        self.reactive = [j for j, o in enumerate(objs)
                         if o.behaviour == "reactive" and not o.ignores_rules and o.policy is not None]  # fmt: skip

    def state(self) -> dict:
        """A copy of the changing part (for snapshots; policy memory deep-copied)."""
        return {"x": self.x.copy(), "thrust": self.thrust.copy(), "angle": self.angle.copy(),
                "ctrl": self.ctrl.copy(), "segment": self.segment.copy(), "memory": copy.deepcopy(self.memory),
                "names": list(self.names)}  # fmt: skip

    def set_state(self, st: dict) -> None:
        """Back to a `state()` copy (rows matched by name; ships not in it keep their state)."""
        rows = {nm: i for i, nm in enumerate(st["names"])}
        for j, nm in enumerate(self.names):
            i = rows.get(nm)
            if i is None or st["x"].shape[1] != self.x.shape[1]:
                continue
            self.x[j], self.thrust[j], self.angle[j] = st["x"][i], st["thrust"][i], st["angle"][i]
            self.ctrl[j], self.segment[j] = st["ctrl"][i], st["segment"][i]
            self.memory[j] = copy.deepcopy(st["memory"][i])


class GuidedTraffic:
    """The guided ships of every world of a core, with the per-type autopilots (one per core)."""

    def __init__(self, n_worlds: int, physics_dt: float) -> None:
        self.groups: list[dict[str, GuidedGroup]] = [{} for _ in range(n_worlds)]
        self.every = max(1, int(round(GUIDED_CONTROL_DT_S / physics_dt)))
        self.control_dt = self.every * physics_dt
        self._ap: dict[str, tuple[SteeringLayout, AutopilotGains]] = {}

    def any(self) -> bool:
        """True when some world has a guided ship."""
        return any(self.groups)

    def autopilot(self, dyn: VesselDynamics, vtype: str) -> tuple[SteeringLayout, AutopilotGains]:
        """The (cached) steering layout and gains of a vessel type in the dynamics' mode."""
        ap = self._ap.get(vtype)
        if ap is None:
            gains = default_gains(dyn.params, dyn.mode)
            ap = self._ap[vtype] = (SteeringLayout.of(dyn.params, dyn.mode, gains), gains)
        return ap

    def build(self, core: WorldCore, b: int, fresh: bool = False) -> None:
        """World b's guided groups from its traffic plan.

        A ship whose plan is the same object as before keeps its state (unless fresh); a new plan
        (also under an old name) starts at its eta0 at its speed, with its commands at equilibrium.
        """
        old = {} if fresh else {id(o): (g, j) for g in self.groups[b].values() for j, o in enumerate(g.objs)}
        by: dict[str, list[TrafficObject]] = {}
        for o in core.traffic[b]:
            if o.motion == "guided":
                by.setdefault(o.model_type, []).append(o)
        groups: dict[str, GuidedGroup] = {}
        for vtype, objs in by.items():
            dyn = core.npc_dynamics(vtype)
            layout, _gains = self.autopilot(dyn, vtype)
            n, K = len(objs), dyn.n_thrusters
            M = max(len(o.waypoints_n) for o in objs) + 1
            route = np.zeros((n, max(M, 2), 2))
            n_points = np.zeros(n, np.int64)
            x = np.zeros((n, dyn.state_size))
            thrust, angle = np.zeros((n, K)), np.full((n, K), 0.5)
            for j, o in enumerate(objs):
                pts = np.vstack([np.asarray(o.eta0_n, float)[None, :2], np.asarray(o.waypoints_n, float)])
                route[j, : len(pts)] = pts
                n_points[j] = max(len(pts), 2)
                if len(pts) == 1:
                    route[j, 1] = pts[0]
                s_ff = float(np.clip(steady_propulsion(layout, np.array([o.speed_mps]))[0], layout.low.max(), 1.0))
                u0 = o.speed_mps - dyn.params.design_speed_mps if dyn.params.model == "mariner" else o.speed_mps
                x[j] = dyn.initial_state(1, eta_n=o.eta0_n, nu_b=np.array([u0, 0.0, 0.0]), thrust=np.full(K, s_ff))[0]
                thrust[j] = dyn.thrust_state(x[j : j + 1])[0]
                angle[j] = dyn.angle_state(x[j : j + 1])[0] if dyn.params.model != "mariner" else 0.5
            g = GuidedGroup(vtype, [o.name for o in objs], objs, x, thrust, angle, np.zeros((n, 2)),
                            np.zeros(n, np.int64), route, n_points, [None] * n)  # fmt: skip
            for j, o in enumerate(objs):
                prev = old.get(id(o))
                if prev is not None and prev[0].objs[prev[1]] is o:
                    pg, i = prev
                    g.x[j], g.thrust[j], g.angle[j] = pg.x[i], pg.thrust[i], pg.angle[i]
                    g.ctrl[j], g.memory[j] = pg.ctrl[i], pg.memory[i]
                    g.segment[j] = min(int(pg.segment[i]), int(g.n_points[j]) - 1)
            groups[vtype] = g
        self.groups[b] = groups

    def pose(self, b: int, name: str) -> np.ndarray | None:
        """Pose (3,) of guided ship `name` of world b, or None."""
        for g in self.groups[b].values():
            if name in g.names:
                return g.x[g.names.index(name), 0:3].copy()
        return None

    # ------------------------------------------------------------------ control
    def control(self, core: WorldCore, worlds: np.ndarray | None) -> None:
        """Guidance, policies and autopilot of every guided ship of `worlds` (None: all) due now."""
        for b in range(core.n_worlds) if worlds is None else (int(w) for w in worlds):
            if self.groups[b] and int(core.steps[b]) % self.every == 0:
                self._control_world(core, b)

    def _control_world(self, core: WorldCore, b: int) -> None:
        records = ship_records(core, b) if any(g.reactive for g in self.groups[b].values()) else {}
        new: list[tuple[GuidedGroup, np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[Any]]] = []
        for vtype, g in self.groups[b].items():
            layout, gains = self._ap[vtype]
            course, speed = g.course0.copy(), g.speed0.copy()
            segment = g.segment
            r = g.on_route
            if len(g.look):
                segment = segment.copy()
                if len(g.look) == len(r):  # every ship on a route: no masking
                    course, segment, _e = los_course(g.x[:, 0:2], g.route, g.n_points, segment, g.look, g.acc)
                else:
                    chi, seg, _e = los_course(g.x[r, 0:2], g.route[r], g.n_points[r], segment[r], g.look, g.acc)
                    course[r] = chi
                    segment[r] = seg
            memory = list(g.memory) if g.reactive else g.memory
            for j in g.reactive:
                o = g.objs[j]
                assert o.policy is not None
                me = records[o.name]._replace(plan_course=float(course[j]), plan_speed=float(speed[j]))
                others = tuple(r for nm, r in records.items() if nm != o.name)
                desired, memory[j] = o.policy(me, others, memory[j])
                if desired is not None:
                    course[j], speed[j] = _check_desired(o.name, desired)
            thrust, angle, ctrl = autopilot_commands(layout, gains, g.x, course, speed, g.ctrl, self.control_dt)
            new.append((g, thrust, angle, ctrl, segment, memory))
        for g, thrust, angle, ctrl, segment, memory in new:  # nothing changes before every policy has answered
            g.thrust, g.angle, g.ctrl, g.segment, g.memory = thrust, angle, ctrl, segment, memory

    # ------------------------------------------------------------------ stepping
    def integrate(self, core: WorldCore, worlds: np.ndarray | None, nsteps: int) -> None:
        """Advance the guided ships of `worlds` (None: all) by nsteps physics steps (commands held)."""
        dt = core.physics_dt
        for b in range(core.n_worlds) if worlds is None else (int(w) for w in worlds):
            if not self.groups[b]:
                continue
            t = core.time_s(b)
            for vtype, g in self.groups[b].items():
                dyn = core._npc_dyn[vtype]  # built by `build`
                env = npc_env(core, b, dyn, g.x, "guided:" + vtype)
                g.x = dyn.step(g.x, g.thrust, g.angle, env, dt, t, nsteps=nsteps, validate=False)

    # ------------------------------------------------------------------ snapshots
    def refs(self, b: int) -> list[tuple[GuidedGroup, tuple[Any, ...]]]:
        """World b's guided state by reference, for `restore_refs` to undo a fused chunk cheaply.

        Control and integration replace these arrays, they never write into them.
        """
        return [(g, (g.x, g.thrust, g.angle, g.ctrl, g.segment, g.memory)) for g in self.groups[b].values()]

    def restore_refs(self, b: int, refs: list[tuple[GuidedGroup, tuple[Any, ...]]]) -> None:
        """Back to the state `refs(b)` returned."""
        for g, (x, thrust, angle, ctrl, segment, memory) in refs:
            g.x, g.thrust, g.angle, g.ctrl, g.segment, g.memory = x, thrust, angle, ctrl, segment, memory

    def get_state(self) -> list[dict[str, dict]]:
        """Copies of every world's guided state."""
        return [{k: g.state() for k, g in w.items()} for w in self.groups]

    def set_state(self, state: list[dict[str, dict]]) -> None:
        """Back to `get_state` copies (after the traffic plans were restored and rebuilt)."""
        for b, w in enumerate(state):
            for vtype, st in w.items():
                g = self.groups[b].get(vtype)
                if g is not None:
                    g.set_state(st)


def _check_desired(name: str, desired: object) -> tuple[float, float]:
    """A policy's (course, speed), validated (ValueError naming the ship and the field)."""
    try:
        course, speed = (float(v) for v in desired)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise ValueError(f"traffic {name} policy: must return None or (course rad, speed m/s), "
                         f"got {desired!r}") from None
    if not math.isfinite(course):
        raise ValueError(f"traffic {name} policy: course must be finite, got {course!r}")
    if not (math.isfinite(speed) and 0.0 <= speed <= MAX_VESSEL_SPEED_MPS):
        raise ValueError(f"traffic {name} policy: speed must be in [0, {MAX_VESSEL_SPEED_MPS:g}] m/s, got {speed!r}")
    return math.remainder(course, 2 * math.pi), speed


def _record(name: str, x: np.ndarray, surge: float, length: float) -> ShipRecord:
    psi, v = float(x[2]), float(x[4])
    return ShipRecord(name, float(x[0]), float(x[1]), psi, math.hypot(surge, v),
                      math.remainder(psi + math.atan2(v, surge), 2 * math.pi), length)  # fmt: skip


def vessel_record(core: WorldCore, b: int, v: int) -> ShipRecord:
    """Vessel v (an own vessel, not traffic) of world b now."""
    s = core.slot(b, v)
    vs = core.vessel(s)
    row = core.x[s : s + 1, : vs.dyn.state_size]
    return _record(core.vessel_names[v], row[0], float(vs.dyn.speed_through_water(row)[0]), vs.length_m)


def ship_records(core: WorldCore, b: int) -> dict[str, ShipRecord]:
    """Every vessel of world b now, by name: own vessels first, then traffic vessels (no buoys)."""
    out: dict[str, ShipRecord] = {name: vessel_record(core, b, v) for v, name in enumerate(core.vessel_names)}
    guided = {nm: (g, j) for g in core.guided.groups[b].values() for j, nm in enumerate(g.names)}
    t = core.time_s(b)
    for o in core.traffic[b]:
        if o.semantic != SemanticClass.VESSEL:
            continue
        if o.name in guided:
            g, j = guided[o.name]
            row = g.x[j : j + 1]
            out[o.name] = _record(o.name, row[0], float(core.npc_dynamics(g.vtype).speed_through_water(row)[0]),
                                  o.length_m)
        elif o.motion == "model":
            for vtype, npc in core.npc[b].items():
                if o.name in npc[3]:
                    row = npc[0][npc[3].index(o.name)][None]
                    out[o.name] = _record(o.name, row[0], float(core.npc_dynamics(vtype).speed_through_water(row)[0]),
                                          o.length_m)
        else:
            eta = o.pose_at(t)
            sog = float(o.speed_mps) if o.motion in ("straight", "waypoints") else 0.0
            out[o.name] = ShipRecord(o.name, float(eta[0]), float(eta[1]), float(eta[2]), sog, float(eta[2]),
                                     o.length_m)
    return out
