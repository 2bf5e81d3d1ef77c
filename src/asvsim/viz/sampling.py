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

from asvsim.viz.frame import FrameInputs, from_simulator, radar_display
from asvsim.world.scene import SceneObject, SemanticClass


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

    def _object(self, name: str, owner: Any, pose: np.ndarray, ident: int, make: Any) -> SceneObject:
        """The SceneObject of `owner` at `pose`, kept while the owner, its pose and its id stay the same."""
        key = pose.tobytes() + ident.to_bytes(8, "little", signed=True)
        kept = self._kept.get(name)
        if kept is not None and kept[0] is owner and kept[1] == key:
            return kept[2]
        obj = make()
        self._kept[name] = (owner, key, obj)
        return obj

    def hulls(self) -> tuple[SceneObject, ...]:
        """`sim.dynamic_objects()`: vessels then traffic at their poses now."""
        core = self._core
        if core is None:
            return tuple(self.sim.dynamic_objects())
        t = core.time_s(0)
        ids = core.dynamic_ids(0)
        out = []
        for v, name in enumerate(core.vessel_names):
            vs = core.vessel(core.slot(0, v))
            eta = core.x[core.slot(0, v), 0:3].copy()
            out.append(self._object(name, vs, eta, ids[name], lambda vs=vs, eta=eta, name=name: SceneObject(
                ids[name], name, SemanticClass.VESSEL, vs.hull(eta), -vs.air_draft_m, vs.draft_m, static=False)))
        for o in core.traffic[0]:
            pose = np.asarray(core.traffic_pose(0, o, t), float)
            out.append(self._object(o.name, o, pose, ids[o.name], lambda o=o, pose=pose: SceneObject(
                ids[o.name], o.name, o.semantic, o.footprint_at_pose(pose), -o.height_m, o.draft_m, static=False)))
        return tuple(out)  # fmt: skip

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
