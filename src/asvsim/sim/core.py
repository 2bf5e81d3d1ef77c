"""The batched world core: a static model apart from batched state, one step for B worlds.

Every world that asvsim steps goes through this module: `Simulator` is the core with B = 1 (plus
sensors and its API), `asvsim.envs.PortNavigationVectorEnv` the core with B = N.

Model (what does not change within an episode; `WorldCore.model_*` members):
    worlds[b]     `WorldStatic`: the scene, its `StaticCollider`, its constant depth (or None)
    vessels[b][v] `VesselSlot`: name, `VesselDynamics` (parameters, mode), air draft, hull radius
    traffic[b]    tuple of `TrafficObject` (the plan: poses are functions of time, or model NPCs)
State (arrays with a leading batch axis over the B x V vessel slots, slot s = b V + v):
    x (BV, S)             vessel states (`VesselDynamics` layout; S = the largest state size)
    thrust, angle (BV, K) commands in force
    steps (B,)            physics steps since the world's reset (clock: steps x physics_dt)
    dist (BV, 6)          current speed, dir, wind speed, dir, wind force, force dir (SI, rad)
    info (BV) / hit (BV,) latched `CollisionInfo` and "a contact since the last clear"
    budget, last_x/_y     broad-phase memory (distance a hull may move before it can touch land)
    npc[b]                model-driven traffic states
    guided                guided target ships (`asvsim.sim.npc.GuidedTraffic`: states, held commands,
                          autopilot and policy memory; control every `GUIDED_CONTROL_DT_S`)

`WorldCore.step(n)` advances every world n physics steps (RK4 at physics_dt): it integrates the
vessels, moves the traffic, tests contacts after every physics step and applies the response
("stop": the vessel is put back to its pose before the step with zero velocity; "none": only
recorded). Contacts, in this order per vessel: static objects whose z-range overlaps the hull's
(-air_draft, draft) (clearing a bridge is no contact), traffic, other vessels, and grounding where
the depth under the hull is below the draft.

Speed: worlds whose physics does not depend on time or position (paper mode, constant depth) are
integrated over up to `MAX_CHUNK_S` in one compiled call; a conservative screen (static clearance
budget, traffic and vessel reach) then finds the worlds that might have touched something, and only
those are re-integrated step by step with the exact per-step test. The result is bit for bit the
same as stepping one physics step at a time.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely

from asvsim.dynamics import Disturbances, PhysicsMode, VesselDynamics
from asvsim.dynamics.limits import SimulationDiverged, all_finite
from asvsim.dynamics.shallow_water import MAX_DRAFT_DEPTH_RATIO
from asvsim.sim.contacts import detect_contacts, screen_contacts
from asvsim.sim.npc import GuidedTraffic, build_model_npcs, npc_env
from asvsim.sim.traffic_kernels import linear_poses
from asvsim.sim.types import CollisionInfo
from asvsim.world.collision import StaticCollider
from asvsim.world.scene import (
    Bathymetry,
    Scene,
    SceneObject,
    SemanticClass,
    TriangleMesh,
    extrude,
    hull_footprint,
    hull_mesh,
)
from asvsim.world.traffic import TrafficObject

#: longest stretch integrated in one call before the contact screen, s.
MAX_CHUNK_S = 0.25
_BACKOFF_CHUNKS = 3
#: fewest steps a chunk with guided ships must hold to be fused (their control update bounds it).
_MIN_GUIDED_CHUNK = 4
DIST_FIELDS = ("current_speed_mps", "current_dir_rad", "wind_speed_mps", "wind_dir_rad", "wind_force_n",
               "wind_force_dir_rad")  # fmt: skip


@dataclass(frozen=True, eq=False)
class WorldStatic:
    """One world's static part: scene, collider and (if constant) depth, m."""

    scene: Scene
    collider: StaticCollider
    const_depth: float | None

    @classmethod
    def of(cls, scene: Scene) -> WorldStatic:
        """The static part of a scene (builds its collider)."""
        depth = None if isinstance(scene.depth, Bathymetry) else float(scene.depth)
        return cls(scene, StaticCollider(scene), depth)


@dataclass(frozen=True, eq=False)
class VesselSlot:
    """A vessel of a world: its name, dynamics (parameters and mode) and hull sizes (m)."""

    name: str
    dyn: VesselDynamics
    air_draft_m: float
    length_m: float = field(init=False)
    beam_m: float = field(init=False)
    draft_m: float = field(init=False)
    radius_m: float = field(init=False)

    def __post_init__(self) -> None:
        p = self.dyn.params
        object.__setattr__(self, "length_m", float(p.length_m))
        object.__setattr__(self, "beam_m", float(p.beam_m))
        object.__setattr__(self, "draft_m", float(p.draft_m))
        object.__setattr__(self, "radius_m", 0.5 * math.hypot(p.length_m, p.beam_m))

    def hull(self, eta: np.ndarray) -> np.ndarray:
        """Hull footprint (P, 2) at pose eta, world NED."""
        return hull_footprint(self.length_m, self.beam_m, eta)


class _Group:
    """Slots that share one VesselDynamics: integrated in one call."""

    def __init__(self, dyn: VesselDynamics, rows: np.ndarray) -> None:
        self.dyn = dyn
        self.rows = rows
        self.S = dyn.state_size
        self.K = dyn.n_thrusters
        contiguous = len(rows) > 0 and bool(np.all(np.diff(rows) == 1))
        self.index: slice | np.ndarray = slice(int(rows[0]), int(rows[-1]) + 1) if contiguous else rows
        self.env: tuple[int, Disturbances] | None = None
        self.views: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None


class WorldCore:
    """B worlds of V vessels each (see the module docstring).

    Args:
        n_worlds: B. vessel_names: the V vessel names (the same in every world).
        physics_dt: physics step, s. mode: physics mode of every vessel.
        collision_response: "stop" or "none".
    """

    def __init__(
        self,
        n_worlds: int,
        vessel_names: Sequence[str],
        *,
        physics_dt: float,
        mode: PhysicsMode = "paper",
        collision_response: str = "stop",
    ) -> None:
        if isinstance(n_worlds, bool) or not isinstance(n_worlds, (int, np.integer)) or n_worlds < 1:
            raise ValueError(f"n_worlds: must be an integer >= 1, got {n_worlds!r}")
        if not vessel_names or len(set(vessel_names)) != len(vessel_names):
            raise ValueError(f"vessel_names: need at least one, all different, got {list(vessel_names)}")
        if not (math.isfinite(physics_dt) and physics_dt > 0):
            raise ValueError(f"physics_dt: must be > 0 s, got {physics_dt!r}")
        if mode not in ("paper", "asvsim"):
            raise ValueError(f"mode: must be 'paper' or 'asvsim', got {mode!r}")
        if collision_response not in ("stop", "none"):
            raise ValueError(f"collision_response: must be 'stop' or 'none', got {collision_response!r}")
        self.n_worlds = int(n_worlds)
        self._diverged: str | None = None  # why the state became non-finite (steps refuse from then on)
        self.vessel_names = tuple(vessel_names)
        self.n_vessels = len(self.vessel_names)
        self.physics_dt = float(physics_dt)
        self._chunk = max(1, int(MAX_CHUNK_S / self.physics_dt + 1e-9))
        self.mode: PhysicsMode = mode
        self.collision_response = collision_response
        B, V = self.n_worlds, self.n_vessels
        n = B * V
        # model
        self.worlds: list[WorldStatic | None] = [None] * B
        self.vessels: list[list[VesselSlot | None]] = [[None] * V for _ in range(B)]
        self.traffic: list[tuple[TrafficObject, ...]] = [()] * B
        self.npc_dist: list[tuple[float, ...]] = [(0.0,) * 6] * B
        self._groups: list[_Group] | None = None
        self._npc_dyn: dict[str, VesselDynamics] = {}
        self._tr: dict[str, np.ndarray] = {}
        self._tr_dirty = True
        self._special: list[tuple[int, int]] = []  # (world, traffic index) of non-straight traffic
        self.clear_geom: list[shapely.Geometry | None] = [None] * n
        self._chunkable = np.zeros(B, bool)
        self._backoff = np.zeros(B, np.int64)  # chunks a world still steps one by one after a near screen
        # state
        self.x = np.zeros((n, 6))
        self.thrust = np.zeros((n, 0))
        self.angle = np.zeros((n, 0))
        self.steps = np.zeros(B, np.int64)
        self.dist = np.zeros((n, 6))
        self._dist_version = 0
        self.info: list[CollisionInfo] = [CollisionInfo() for _ in range(n)]
        self.hit = np.zeros(n, bool)
        # broad-phase memory per slot (Python floats: read and written every step one by one)
        self.budget: list[float] = [0.0] * n
        self.last_x: list[float] = [0.0] * n
        self.last_y: list[float] = [0.0] * n
        self.npc: list[dict[str, list]] = [{} for _ in range(B)]
        self._has_npc = False
        self.guided = GuidedTraffic(B, self.physics_dt)
        self.npc_env_cache: dict[tuple[int, str], tuple[tuple, Disturbances]] = {}
        self._has_guided = False
        self.radius = np.zeros(n)
        self._slot_depth = np.full(n, np.nan)  # constant depth of each slot's world (nan: bathymetry)

    # ------------------------------------------------------------------ model
    def set_max_chunk(self, seconds: float) -> None:
        """Longest stretch (s) integrated in one call before the contact screen (default `MAX_CHUNK_S`).

        Any length gives the same result as single steps (a world the screen finds near something is
        stepped one by one); longer chunks pay off in open water, e.g. sea-going ships far apart.
        """
        if not (isinstance(seconds, (int, float)) and math.isfinite(seconds) and 0 < seconds <= 60.0):
            raise ValueError(f"max chunk must be in (0, 60] s, got {seconds!r}")
        self._chunk = max(1, int(seconds / self.physics_dt + 1e-9))

    def set_guided_control_period(self, seconds: float) -> None:
        """Control period of the guided ships (default `npc.GUIDED_CONTROL_DT_S`), rounded to whole steps.

        Sea-going ships need no 10 Hz autopilot; a longer period lets the core fuse the steps between
        updates (`step`), which is where open-water encounter runs spend their time.
        """
        if not (isinstance(seconds, (int, float)) and math.isfinite(seconds) and 0 < seconds <= 60.0):
            raise ValueError(f"guided control period must be in (0, 60] s, got {seconds!r}")
        self.guided.every = max(1, int(round(seconds / self.physics_dt)))
        self.guided.control_dt = self.guided.every * self.physics_dt

    def slot(self, b: int, v: int) -> int:
        """Flat index of vessel v of world b."""
        return b * self.n_vessels + v

    def set_world(self, b: int, world: WorldStatic) -> None:
        """Put world b in a (new) static world; the caller resets it afterwards."""
        self.worlds[b] = world
        self._model_changed(b)

    def set_vessel(self, b: int, v: int, vessel: VesselSlot) -> None:
        """Give vessel v of world b a (new) model; its state is reset by `reset_world`."""
        if self.vessels[b][v] is not vessel:
            old = self.vessels[b][v]
            self.vessels[b][v] = vessel
            if old is None or old.dyn is not vessel.dyn:
                self._groups = None
            s = self.slot(b, v)
            self.radius[s] = vessel.radius_m
            S, K = vessel.dyn.state_size, vessel.dyn.n_thrusters
            if S > self.x.shape[1]:
                self.x = np.hstack([self.x, np.zeros((len(self.x), S - self.x.shape[1]))])
                self._groups = None
            if K > self.thrust.shape[1]:
                pad = np.zeros((len(self.x), K - self.thrust.shape[1]))
                self.thrust = np.hstack([self.thrust, pad])
                self.angle = np.hstack([self.angle, pad + 0.5])
                self._groups = None
        self._model_changed(b)

    def _model_changed(self, b: int) -> None:
        w = self.worlds[b]
        slots = self.vessels[b]
        for v, vs in enumerate(slots):
            s = self.slot(b, v)
            self._slot_depth[s] = np.nan if w is None or w.const_depth is None else w.const_depth
            if w is not None and vs is not None:
                self.clear_geom[s] = w.collider.clearance_geometry(vs.air_draft_m, vs.draft_m)
        self._chunkable[b] = (
            w is not None and w.const_depth is not None and self.mode == "paper" and not self.npc[b]
            and all(vs is not None and w.const_depth >= vs.draft_m for vs in slots)
        )  # fmt: skip
        for g in self._groups or ():
            g.env = None

    def groups(self) -> list[_Group]:
        """The slot groups (one per VesselDynamics), rebuilt after a vessel model changed."""
        if self._groups is None:
            by: dict[int, tuple[VesselDynamics, list[int]]] = {}
            for b in range(self.n_worlds):
                for v in range(self.n_vessels):
                    vs = self.vessels[b][v]
                    if vs is None:
                        continue
                    by.setdefault(id(vs.dyn), (vs.dyn, []))[1].append(self.slot(b, v))
            self._groups = [_Group(dyn, np.array(rows, np.int64)) for dyn, rows in by.values()]
            for g in self._groups:
                if isinstance(g.index, slice) and g.S == self.x.shape[1]:  # contiguous views: stepped in place
                    g.views = (self.x[g.index, : g.S], self.thrust[g.index, : g.K], self.angle[g.index, : g.K])
        return self._groups

    def vessel(self, s: int) -> VesselSlot:
        """The model of flat slot s."""
        vs = self.vessels[s // self.n_vessels][s % self.n_vessels]
        assert vs is not None
        return vs

    # ------------------------------------------------------------------ traffic
    def set_traffic(self, b: int, objects: Sequence[TrafficObject]) -> None:
        """World b's traffic plan.

        Model NPCs keep their state if already present (by name), guided ships if their plan is the
        same object (`asvsim.sim.npc.GuidedTraffic.build`).
        """
        objs = tuple(objects)
        for o in objs:
            if o.motion == "model":
                self.npc_dynamics(o.model_type)  # raises for an unknown type before any change
            elif o.motion == "guided":
                self.guided.autopilot(self.npc_dynamics(o.model_type), o.model_type)
        self.traffic[b] = objs
        self._build_npcs(b)
        self.guided.build(self, b)
        self._has_guided = self.guided.any()
        self._tr_dirty = True
        self._has_npc = any(self.npc)
        self._model_changed(b)

    def npc_dynamics(self, vtype: str) -> VesselDynamics:
        """The (shared) dynamics of a model-driven traffic type."""
        from asvsim.vessels import get_vessel

        dyn = self._npc_dyn.get(vtype)
        if dyn is None:
            try:
                params = get_vessel(vtype)
            except ValueError as exc:  # get_vessel names the known types
                raise ValueError(f"traffic model_type: {exc}") from None
            dyn = self._npc_dyn[vtype] = VesselDynamics(params, mode=self.mode)
        return dyn

    def _build_npcs(self, b: int) -> None:
        self.npc[b] = build_model_npcs(self, b)

    def traffic_arrays(self) -> dict[str, np.ndarray]:
        """Traffic plans as (B, T) arrays.

        eta0 (B, T, 3), speed (m/s; moving straight or along waypoints, else 0), t0 (s), radius (m),
        valid; `special`: (b, k) of waypoint/model objects.
        """
        if self._tr_dirty:
            B = self.n_worlds
            T = max((len(t) for t in self.traffic), default=0)
            eta0 = np.zeros((B, T, 3))
            speed = np.zeros((B, T))
            t0 = np.zeros((B, T))
            radius = np.zeros((B, T))
            valid = np.zeros((B, T), bool)
            special: list[tuple[int, int]] = []
            for b, objs in enumerate(self.traffic):
                for k, o in enumerate(objs):
                    eta0[b, k] = o.eta0_n
                    moving = o.motion == "straight" and o.speed_mps != 0.0
                    speed[b, k] = o.speed_mps if moving else 0.0
                    t0[b, k] = o.t0_s
                    radius[b, k] = 0.5 * math.hypot(o.length_m, o.beam_m)
                    valid[b, k] = True
                    if o.motion in ("waypoints", "model", "guided"):
                        special.append((b, k))
                        speed[b, k] = o.speed_mps if o.motion == "waypoints" else 0.0
            self._tr = {"eta0": eta0, "speed": speed, "t0": t0, "radius": radius, "valid": valid,
                        "special": np.array(special, np.int64).reshape(-1, 2)}  # fmt: skip
            self._special = special
            self._tr_dirty = False
        return self._tr

    def traffic_pose(self, b: int, o: TrafficObject, t: float) -> np.ndarray:
        """Pose (3,) of one traffic object of world b at time t (model-driven: its integrated state)."""
        if o.motion == "model":
            for x, _th, _an, names in self.npc[b].values():
                if o.name in names:
                    return x[names.index(o.name), 0:3].copy()
        elif o.motion == "guided":
            pose = self.guided.pose(b, o.name)
            if pose is not None:
                return pose
        return o.pose_at(t)

    def traffic_poses(self, worlds: np.ndarray, t: np.ndarray) -> np.ndarray:
        """(n, T, 3) traffic poses of `worlds` at their times t (n,), s (padding: zeros)."""
        tr = self.traffic_arrays()
        t = np.asarray(t, float)
        out = linear_poses(tr["eta0"][worlds], tr["speed"][worlds], tr["t0"][worlds],
                           t if t.ndim == 1 else np.full(len(worlds), float(t)))  # fmt: skip
        if self._special:
            pos = {int(b): i for i, b in enumerate(worlds)}
            for b, k in self._special:
                i = pos.get(b)
                if i is not None:
                    out[i, k] = self.traffic_pose(b, self.traffic[b][k], float(t[i]))
        return out

    def dynamic_ids(self, b: int) -> dict[str, int]:
        """Instance ids of world b's vessels then traffic (continuing after the scene's)."""
        w = self.worlds[b]
        assert w is not None
        start = w.scene.next_instance_id
        names = list(self.vessel_names) + [o.name for o in self.traffic[b]]
        return {nm: start + k for k, nm in enumerate(names)}

    def dynamic_objects(self, b: int) -> tuple[SceneObject, ...]:
        """World b's vessels then traffic as SceneObjects at their current poses.

        The instance ids come from `dynamic_ids`; index i matches `object_index ==
        len(scene.objects) + i` of `dynamic_meshes`.
        """
        t = self.time_s(b)
        ids = self.dynamic_ids(b)
        out = []
        for v, name in enumerate(self.vessel_names):
            vs = self.vessel(self.slot(b, v))
            out.append(SceneObject(ids[name], name, SemanticClass.VESSEL, vs.hull(self.x[self.slot(b, v), 0:3]),
                                   -vs.air_draft_m, vs.draft_m, static=False))  # fmt: skip
        for o in self.traffic[b]:
            fp = o.footprint_at_pose(self.traffic_pose(b, o, t))
            out.append(SceneObject(ids[o.name], o.name, o.semantic, fp, -o.height_m, o.draft_m, static=False))
        return tuple(out)

    def dynamic_meshes(self, b: int, exclude: str | Sequence[str] | None = None) -> TriangleMesh:
        """Meshes of world b's vessels and traffic now.

        object_index continues after the scene's objects (vessels first), so it indexes
        `scene.objects + dynamic_objects(b)`.
        """
        skip = {exclude} if isinstance(exclude, str) else set(exclude or ())
        w = self.worlds[b]
        assert w is not None
        base = len(w.scene.objects)
        t = self.time_s(b)
        V = self.n_vessels
        meshes = []
        for v, name in enumerate(self.vessel_names):
            if name in skip:
                continue
            vs = self.vessel(self.slot(b, v))
            eta = self.x[self.slot(b, v), 0:3]
            meshes.append(hull_mesh(vs.length_m, vs.beam_m, vs.air_draft_m, eta, vs.draft_m, base + v))
        for k, o in enumerate(self.traffic[b], start=V):
            if o.name in skip:
                continue
            if o.is_buoy:
                meshes.append(extrude(o.footprint_at(t), -o.height_m, o.draft_m, base + k))
            else:
                eta_o = self.traffic_pose(b, o, t)
                meshes.append(hull_mesh(o.length_m, o.beam_m, o.height_m, eta_o, o.draft_m, base + k))
        return TriangleMesh.concatenate(meshes)

    # ------------------------------------------------------------------ state
    def reset_world(self, b: int, eta0_n: np.ndarray) -> None:
        """World b back to t = 0: vessels at `eta0_n` (V, 3) at rest, neutral commands, clear latches."""
        self._diverged = None
        self.steps[b] = 0
        for v in range(self.n_vessels):
            s = self.slot(b, v)
            dyn = self.vessel(s).dyn
            S, K = dyn.state_size, dyn.n_thrusters
            self.x[s] = 0.0
            self.x[s, :S] = dyn.initial_state(1, eta_n=np.asarray(eta0_n[v], float)[None])[0]
            self.thrust[s] = 0.0
            self.thrust[s, :K] = self.x[s, 6 : 6 + K]
            self.angle[s] = 0.5
            self.info[s] = CollisionInfo()
            self.hit[s] = False
            self.budget[s] = self.last_x[s] = self.last_y[s] = 0.0
        if self.guided.groups[b]:
            self.guided.build(self, b, fresh=True)

    def set_disturbances(self, s: int, values: Sequence[float]) -> None:
        """Disturbances of slot s (`DIST_FIELDS` order)."""
        self.dist[s] = values
        self._dist_version += 1

    def forget_broad_phase(self, slots: Sequence[int] | None = None) -> None:
        """Clear the static-clearance budgets (after teleports, resets, restores, new scenes)."""
        for s in range(len(self.budget)) if slots is None else slots:
            self.budget[s] = self.last_x[s] = self.last_y[s] = 0.0

    def time_s(self, b: int) -> float:
        """Simulation time of world b, s."""
        return int(self.steps[b]) * self.physics_dt

    def get_state(self) -> dict:
        """A copy of the whole state (for snapshots)."""
        return {
            "x": self.x.copy(), "thrust": self.thrust.copy(), "angle": self.angle.copy(),
            "steps": self.steps.copy(), "dist": self.dist.copy(), "info": list(self.info), "hit": self.hit.copy(),
            "traffic": list(self.traffic),
            "npc": [{k: [g[0].copy(), g[1].copy(), g[2].copy(), list(g[3])] for k, g in w.items()} for w in self.npc],
            "guided": self.guided.get_state(),
        }  # fmt: skip

    def set_state(self, state: dict) -> None:
        """Return to a `get_state` copy (model unchanged, broad phase forgotten)."""
        self._diverged = None
        if state["x"].shape != self.x.shape:
            raise ValueError("restore: snapshot is from a simulator with other vessels")
        self.x[:] = state["x"]
        self.thrust[:] = state["thrust"]
        self.angle[:] = state["angle"]
        self.steps[:] = state["steps"]
        self.dist[:] = state["dist"]
        self._dist_version += 1
        self.info = list(state["info"])
        self.hit[:] = state["hit"]
        for b, objs in enumerate(state["traffic"]):
            self.traffic[b] = objs
            self.npc[b] = {}
            self._build_npcs(b)
            for vt, (x, th, an, _names) in state["npc"][b].items():
                g = self.npc[b][vt]
                g[0], g[1], g[2] = x.copy(), th.copy(), an.copy()
            self.guided.build(self, b, fresh=True)
            self._model_changed(b)
        self.guided.set_state(state.get("guided", []))
        self._has_npc = any(self.npc)
        self._has_guided = self.guided.any()
        self._tr_dirty = True
        self.forget_broad_phase()

    # ------------------------------------------------------------------ disturbances
    def _depth(self, rows: np.ndarray | slice, draft: float) -> np.ndarray:
        out = self._slot_depth[rows].copy()
        bad = np.isnan(out)
        if bad.any():
            r = np.arange(len(self._slot_depth))[rows]
            for j in np.flatnonzero(bad):
                w = self.worlds[int(r[j]) // self.n_vessels]
                out[j] = w.scene.depth_at(self.x[r[j] : r[j] + 1, 0:2])[0]  # type: ignore[union-attr]
        return np.maximum(out, draft / MAX_DRAFT_DEPTH_RATIO)

    def _env(self, g: _Group, rows: np.ndarray | None = None) -> Disturbances:
        """Disturbances of a group's rows (all of them: cached while nothing changes)."""
        full = rows is None
        r = g.index if rows is None else rows
        if full and g.env is not None and g.env[0] == self._dist_version:
            return g.env[1]
        d = self.dist[r]
        depth = self._depth(r, g.dyn.params.draft_m)
        env = Disturbances(
            current_speed=d[:, 0], current_dir=d[:, 1], wind_speed=d[:, 2], wind_dir=d[:, 3],
            wind_force=d[:, 4], wind_force_dir=d[:, 5], depth=depth,
        )  # fmt: skip
        if full and not np.isnan(self._slot_depth[r]).any():
            g.env = (self._dist_version, env)
        return env

    def nu_dot(self, slots: np.ndarray) -> np.ndarray:
        """Body-frame accelerations (n, 3) of `slots` at their current state and commands."""
        out = np.zeros((len(slots), 3))
        where = {int(s): j for j, s in enumerate(slots)}
        for g in self.groups():
            sel = [s for s in g.rows if int(s) in where]
            if not sel:
                continue
            r = np.array(sel, np.int64)
            env = self._env(g) if len(r) == len(g.rows) else self._env(g, r)
            t = self.time_s(int(r[0]) // self.n_vessels)
            nd = g.dyn.nu_dot(self.x[r, : g.S], self.thrust[r, : g.K], self.angle[r, : g.K], env, t)
            out[[where[int(s)] for s in r]] = nd
        return out

    # ------------------------------------------------------------------ stepping
    def _integrate(self, worlds: np.ndarray | None, nsteps: int) -> None:
        """Advance the vessels (and model traffic) of `worlds` (None = all) by nsteps."""
        V = self.n_vessels
        dt = self.physics_dt
        if self._has_guided:  # guided ships' commands at the step's start (worlds with them step one by one)
            self.guided.control(self, worlds)
        if worlds is None and self.n_worlds == 1:  # the Simulator's case: one clock, state views
            t = int(self.steps[0]) * dt
            for g in self._groups if self._groups is not None else self.groups():
                if g.views is not None:
                    x, th, an = g.views
                    g.dyn.step(x, th, an, self._env(g), dt, t, nsteps=nsteps, validate=False, out=x)
                else:
                    i, S, K = g.index, g.S, g.K
                    self.x[i, :S] = g.dyn.step(self.x[i, :S], self.thrust[i, :K], self.angle[i, :K], self._env(g), dt,
                                               t, nsteps=nsteps, validate=False)  # fmt: skip
            if self._has_npc:
                self._integrate_npcs(None, nsteps)
            if self._has_guided:
                self.guided.integrate(self, None, nsteps)
            return
        wmask = None
        if worlds is not None:
            wmask = np.zeros(self.n_worlds, bool)
            wmask[worlds] = True
            if wmask.all():
                worlds = None
        for g in self.groups():
            if worlds is None or wmask is None:
                idx, env = g.index, self._env(g)
                t = self.time_s(int(g.rows[0]) // V)
                if self.mode == "asvsim" and self.n_worlds > 1:
                    self._integrate_by_clock(g, g.rows, nsteps)
                    continue
            else:
                sel = wmask[g.rows // V]
                if not sel.any():
                    continue
                if sel.all():
                    idx, env = g.index, self._env(g)
                else:
                    idx = g.rows[sel]
                    env = self._env(g, idx)
                if self.mode == "asvsim" and self.n_worlds > 1:
                    self._integrate_by_clock(g, g.rows[sel], nsteps)
                    continue
                t = self.time_s(int(g.rows[sel][0]) // V)
            S, K = g.S, g.K
            self.x[idx, :S] = g.dyn.step(self.x[idx, :S], self.thrust[idx, :K], self.angle[idx, :K], env, dt, t,
                                         nsteps=nsteps, validate=False)  # fmt: skip
        self._integrate_npcs(worlds, nsteps)
        if self._has_guided:
            self.guided.integrate(self, worlds, nsteps)

    def _integrate_npcs(self, worlds: np.ndarray | None, nsteps: int) -> None:
        """Advance the model-driven traffic of `worlds` (None = all) by nsteps."""
        if not self._has_npc:
            return
        dt = self.physics_dt
        for b in range(self.n_worlds) if worlds is None else worlds:
            if not self.npc[b]:
                continue
            t = self.time_s(int(b))
            for vtype, npc in self.npc[b].items():
                dyn = self._npc_dyn[vtype]
                env = npc_env(self, int(b), dyn, npc[0], "model:" + vtype)
                npc[0] = dyn.step(npc[0], npc[1], npc[2], env, dt, t, nsteps=nsteps)

    def _integrate_by_clock(self, g: _Group, rows: np.ndarray, nsteps: int) -> None:
        """Integrate by clock: asvsim mode reads the time (gusts), so rows of worlds at different clocks step apart."""
        V = self.n_vessels
        clocks = self.steps[rows // V]
        for k in np.unique(clocks):
            r = rows[clocks == k]
            S, K = g.S, g.K
            self.x[r, :S] = g.dyn.step(self.x[r, :S], self.thrust[r, :K], self.angle[r, :K], self._env(g, r),
                                       self.physics_dt, int(k) * self.physics_dt, nsteps=nsteps, validate=False)

    def step(self, nsteps: int = 1) -> None:
        """Advance every world `nsteps` physics steps (contacts tested after each one).

        Raises:
            SimulationDiverged: a vessel's state became non-finite (named, with the time).
        """
        if self._diverged is not None:
            raise SimulationDiverged(self._diverged)
        if nsteps == 1:
            self._single_step(None)
            return
        chunk = self._chunk
        left = int(nsteps)
        while left > 0:
            k = min(chunk, left)
            fuse = k > 1
            if self._has_guided:  # a chunk holds the guided ships' commands: it ends at their next control update
                every = self.guided.every
                k = min(k, int((every - self.steps % every).min()))  # no world's control update inside it
                fuse = k >= _MIN_GUIDED_CHUNK  # shorter: the screen costs more than single steps
            if not fuse or not self._chunkable.any():
                for _ in range(k):
                    self._single_step(None)
            else:
                self._chunk_step(k)
            left -= k

    def _check_finite(self) -> None:
        """Raise `SimulationDiverged` naming the first vessel whose state is not finite."""
        x = self.x
        if all_finite(x):
            return
        bad = ~np.isfinite(x).all(axis=1)
        row = int(np.flatnonzero(bad)[0])
        b, v = divmod(row, self.n_vessels)
        self._diverged = (
            f"the state of vessel {self.vessel_names[v]!r} (world {b}) became non-finite by t = {self.time_s(b):.3f} s;"
            " the disturbances, commands or physics step are outside what the model can integrate"
        )
        raise SimulationDiverged(self._diverged)

    def _single_step(self, worlds: np.ndarray | None) -> None:
        before = self.x[:, 0:3].copy()
        self._integrate(worlds, 1)
        self._check_finite()  # before the contact tests read the new positions
        if worlds is None:
            if self.n_worlds == 1:
                self.steps[0] += 1
                detect_contacts(self, 0, before)
                return
            self.steps += 1
            for b in range(self.n_worlds):
                detect_contacts(self, b, before)
        else:
            self.steps[worlds] += 1
            for b in worlds:
                detect_contacts(self, int(b), before)

    def _chunk_step(self, k: int) -> None:
        V = self.n_vessels
        # A world found near an obstacle steps one by one for the next few chunks before it tries
        # a fused chunk again (in a lasting contact every attempt would be undone).
        fused = self._chunkable & (self._backoff == 0)
        self._backoff[self._backoff > 0] -= 1
        chunk_w = np.flatnonzero(fused)
        slow_w = np.flatnonzero(~fused)
        if len(chunk_w) == 0:
            for _ in range(k):
                self._single_step(None)
            return
        x0 = self.x.copy()
        steps0 = self.steps.copy()
        memory0 = (list(self.budget), list(self.last_x), list(self.last_y))
        guided0 = {int(b): self.guided.refs(int(b)) for b in chunk_w} if self._has_guided else {}
        traffic0 = self.traffic_poses(chunk_w, steps0[chunk_w] * self.physics_dt) if guided0 else None
        self._integrate(None if len(slow_w) == 0 else chunk_w, k)
        self.steps[chunk_w] += k
        self._check_finite()
        near_w = screen_contacts(self, chunk_w, x0, steps0, k, traffic0)
        self._backoff[near_w] = _BACKOFF_CHUNKS
        redo = np.union1d(near_w, slow_w).astype(np.int64) if len(near_w) or len(slow_w) else near_w
        if len(near_w):
            rows = (near_w[:, None] * V + np.arange(V)[None, :]).ravel()
            self.x[rows] = x0[rows]
            for r in rows.tolist():
                self.budget[r], self.last_x[r], self.last_y[r] = memory0[0][r], memory0[1][r], memory0[2][r]
            self.steps[near_w] = steps0[near_w]
            for b in near_w.tolist():
                if b in guided0:
                    self.guided.restore_refs(b, guided0[b])
        if len(redo):
            every = len(redo) == self.n_worlds
            for _ in range(k):
                self._single_step(None if every else redo)

