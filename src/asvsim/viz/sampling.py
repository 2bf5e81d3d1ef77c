"""A recording's frame of a `Simulator`, read from its world core: `frame.from_simulator`'s values.

`from_simulator` goes through `Simulator.vessel_state` (which also works out accelerations and
thruster states a recording does not keep) and `Simulator.dynamic_objects` (every hull rebuilt at
every call). Sampling a run at 10 Hz that way costs about a twentieth of the simulation itself, so
`FrameSampler` reads only what a frame holds from the one-world core (`Simulator.core`, world 0:
the state rows `x`, the commands in force, the vessels' hulls and the traffic poses) and keeps the
`SceneObject` of each vessel and traffic object while its pose does not change (moored traffic,
buoys). The frames are equal to `from_simulator`'s (tested field by field); a simulator without a
world core is sampled with `from_simulator`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from asvsim.sim.core import VesselSlot
from asvsim.viz.frame import FrameInputs, from_simulator, radar_display
from asvsim.world.scene import SceneObject, SemanticClass, hull_footprints
from asvsim.world.traffic import TrafficObject


def _plain_hull(owner: Any) -> bool:
    """True if the outline of `owner` is `hull_footprint(owner.length_m, owner.beam_m, pose)`.

    Vessels (`VesselSlot.hull`) and traffic ships (`TrafficObject.footprint_at_pose`, not buoys),
    where their classes do not override those methods.
    """
    if isinstance(owner, TrafficObject):
        return type(owner).footprint_at_pose is TrafficObject.footprint_at_pose and not owner.is_buoy
    return isinstance(owner, VesselSlot) and type(owner).hull is VesselSlot.hull


def _traffic_pose(core: Any, o: TrafficObject, t: float) -> np.ndarray:
    """`core.traffic_pose(0, o, t)` as floats; the start pose itself (not a copy) of objects that stay there."""
    if o.motion == "static" or (o.speed_mps == 0.0 and o.motion not in ("model", "guided")):
        return np.asarray(o.eta0_n, float)
    return np.asarray(core.traffic_pose(0, o, t), float)


class FrameSampler:
    """Frames of vessel `ego` of `sim` (read only).

    Args:
        sim: the simulator.
        ego: the vessel the frames describe.
    """

    def __init__(self, sim: Any, ego: str) -> None:
        self.sim = sim
        self.ego = ego
        core = getattr(sim, "core", None)
        self._core = core if core is not None and getattr(core, "n_worlds", 1) == 1 else None
        self._kept: dict[str, tuple[Any, bytes, SceneObject]] = {}
        if self._core is not None:
            self._slot = self._core.slot(0, list(self._core.vessel_names).index(ego))
            self._vessel_slots = [self._core.slot(0, v) for v in range(len(self._core.vessel_names))]
        self._ids_of: tuple[Any, Any, dict[str, tuple[int, bytes]]] | None = None

    def _ids(self) -> dict[str, tuple[int, bytes]]:
        """Name -> (instance id, its 8 bytes) of `core.dynamic_ids(0)`.

        Kept while world 0's static part and traffic plan are the same objects.
        """
        core: Any = self._core
        world, traffic = core.worlds[0], core.traffic[0]
        kept = self._ids_of
        if kept is None or kept[0] is not world or kept[1] is not traffic:
            ids = {k: (v, v.to_bytes(8, "little", signed=True)) for k, v in core.dynamic_ids(0).items()}
            kept = self._ids_of = (world, traffic, ids)
        return kept[2]

    def _poses(self) -> list[tuple[str, Any, np.ndarray, int, bytes]]:
        """(name, owner, pose (3,) x_n, y_n, psi, instance id, key) of the vessels then the traffic, now.

        The key (the pose's bytes and the id's) is what a kept object is recognised by.
        """
        core: Any = self._core
        t = core.time_s(0)
        ids = self._ids()
        x = core.x
        out = []
        for name, s in zip(core.vessel_names, self._vessel_slots, strict=True):
            pose = x[s, 0:3].copy()
            ident, tag = ids[name]
            out.append((name, core.vessel(s), pose, ident, pose.tobytes() + tag))
        for o in core.traffic[0]:
            pose = _traffic_pose(core, o, t)
            ident, tag = ids[o.name]
            out.append((o.name, o, pose, ident, pose.tobytes() + tag))
        return out

    def _keep(
        self, name: str, owner: Any, pose: np.ndarray, ident: int, key: bytes, footprint: np.ndarray | None
    ) -> SceneObject:
        """A new SceneObject of a vessel (`VesselSlot`) or traffic object at `pose`, kept for `name` under `key`.

        `footprint`: its outline at `pose` if already worked out, else None (the owner's own).
        """
        if isinstance(owner, TrafficObject):
            fp = owner.footprint_at_pose(pose) if footprint is None else footprint
            obj = SceneObject(ident, name, owner.semantic, fp, -owner.height_m, owner.draft_m, static=False)
        else:
            fp = owner.hull(pose) if footprint is None else footprint
            obj = SceneObject(ident, name, SemanticClass.VESSEL, fp, -owner.air_draft_m, owner.draft_m, static=False)
        self._kept[name] = (owner, key, obj)
        return obj

    def hulls(self) -> tuple[SceneObject, ...]:
        """`sim.dynamic_objects()`: vessels then traffic at their poses now.

        An object is kept while its owner, pose and id are the same; the others are made again,
        the outlines of those that are plain hulls (`scene.hull_footprint` of their length and
        beam) in one pass (`hull_footprints`).
        """
        if self._core is None:
            return tuple(self.sim.dynamic_objects())
        poses = self._poses()
        got = self._kept.get
        out: list[SceneObject | None] = []
        new: list[int] = []
        for k, (name, owner, _pose, _ident, key) in enumerate(poses):
            kept = got(name)
            if kept is not None and kept[0] is owner and kept[1] == key:
                out.append(kept[2])
            else:
                out.append(None)
                new.append(k)
        if new:
            ships = [k for k in new if _plain_hull(poses[k][1])]
            outlines: dict[int, np.ndarray] = {}
            if ships:
                sizes = [(float(poses[k][1].length_m), float(poses[k][1].beam_m)) for k in ships]
                fps = hull_footprints(sizes, np.array([poses[k][2] for k in ships]))
                outlines = dict(zip(ships, fps, strict=True))
            for k in new:
                out[k] = self._keep(*poses[k], outlines.get(k))
        return tuple(o for o in out if o is not None)

    def frame(
        self,
        *,
        waypoints_n: np.ndarray | None = None,
        plan_n: np.ndarray | None = None,
        radar: Any = None,
        camera_rgb: np.ndarray | None = None,
        notes: Mapping[str, str] | None = None,
        trail: Callable[[float, float], np.ndarray] | None = None,
    ) -> FrameInputs:
        """`from_simulator(sim, ego, waypoints_n=..., plan_n=..., radar=..., camera_rgb=..., notes=...)`.

        `trail(x_n, y_n)` of the ego's position, if given, makes the frame's `trail_n`.
        """
        core, sim = self._core, self.sim
        if core is None:
            f = from_simulator(sim, self.ego, waypoints_n=waypoints_n, plan_n=plan_n, radar=radar,
                               camera_rgb=camera_rgb, notes=notes)  # fmt: skip
            return f if trail is None else replace(f, trail_n=trail(float(f.ego_eta_n[0]), float(f.ego_eta_n[1])))
        s = self._slot
        vs = core.vessel(s)
        dyn = vs.dyn
        x = core.x[s : s + 1, : dyn.state_size]
        nu = x[0, 3:6].copy()
        nu[0] = dyn.speed_through_water(x)[0]
        k = dyn.n_thrusters
        commands = tuple(zip(core.thrust[s, :k].tolist(), core.angle[s, :k].tolist(), strict=True))
        goal = getattr(sim, "goal_n", None)
        if waypoints_n is None and goal is not None:
            waypoints_n = np.asarray(goal, float).reshape(-1, 2)
        eta = x[0, 0:3].copy()
        return FrameInputs(
            time_s=float(sim.time_s),
            ego_name=self.ego,
            ego_eta_n=eta,
            ego_nu_b=nu,
            hulls=self.hulls(),
            commands=commands,
            trail_n=None if trail is None else trail(float(eta[0]), float(eta[1])),
            waypoints_n=waypoints_n,
            radar_image=radar_display(radar),
            camera_rgb=camera_rgb,
            plan_n=plan_n,
            collided=bool(sim.collision_info(self.ego).has_collided),
            notes=dict(notes or {}),
        )
