"""What a sensor reads of a running simulator (duck-typed: `asvsim.sim` sits above this layer).

A sensor's `update(sim, vessel_name, t)` (the `asvsim.sim.Sensor` protocol) uses only the
simulator's public API: `sim.scene.static_mesh()`, `sim.dynamic_meshes()`, `sim.all_objects()`,
`sim.vessel_state(name)` and `sim.disturbances(name)`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from asvsim.sensors.frames import BodyPose
from asvsim.sensors.raycast import SceneCaster


class CasterCache:
    """A `SceneCaster` for a simulator: the static scene built once, the moving hulls at every call.

    The static scene is built once per scene object; the moving hulls (vessels, traffic; the
    carrying vessel included) are rebuilt at every call.

    Several sensors may share one cache (pass it to their constructors) to build the static
    Embree scene only once (a cache serves one simulator thread at a time).
    """

    def __init__(self, *, threads: int = 1) -> None:
        self.threads = threads
        self._scene: Any = None
        self._caster: SceneCaster | None = None

    def for_sim(self, sim: Any) -> SceneCaster:
        """The caster with the simulator's current dynamic geometry."""
        if self._caster is None or sim.scene is not self._scene:
            if self._caster is not None:
                self._caster.close()
            self._scene = sim.scene
            self._caster = SceneCaster(sim.scene.static_mesh(), threads=self.threads)
        # rebuilt at every call (about a millisecond for 20 hulls): poses may change without a step
        # (set_pose, restore), so no cache key on the clock is safe
        self._caster.set_dynamic(sim.dynamic_meshes())
        return self._caster


def body_pose(sim: Any, vessel_name: str) -> BodyPose:
    """The pose of one simulated vessel (3-DOF, on the water surface)."""
    st = sim.vessel_state(vessel_name)
    return BodyPose.from_eta(np.asarray(st.eta_n, float)[None, :])
