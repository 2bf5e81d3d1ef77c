"""The harbour chart world in the real Simulator: bridge clearance, quay, shoal, buoy colours in the camera."""

from __future__ import annotations

import math

import numpy as np
import pytest
from chartcells import harbour_cell_fixture, harbour_world_fixture  # noqa: F401 (pytest fixtures)

from asvsim.sensors.camera.render import egl_available
from asvsim.sim import Simulator, VesselSpec
from asvsim.world.scene import SemanticClass

FULL = ([1.0, 1.0], [0.5, 0.5])  # MilliAmpere: both azimuth thrusters full ahead, straight


def _run_until(sim: Simulator, name: str, seconds: float) -> bool:
    for _ in range(int(round(seconds / sim.physics_dt))):
        sim.step()
        if sim.collision_info(name).has_collided:
            return True
    return False


@pytest.mark.parametrize(("air_draft", "hits"), [(6.0, False), (9.0, True)])
def test_passing_under_the_bridge(harbour_world, air_draft, hits):
    # Bridge deck x in [200, 210], VERCLR 8 m; pylons at y = 50 and 150: go north at y = 100.
    sim = Simulator(harbour_world.scene, [VesselSpec("ego", "milliampere", (185.0, 100.0, 0.0), air_draft_m=air_draft)],
                    physics_dt=0.02)  # fmt: skip
    sim.set_controls("ego", *FULL)
    assert _run_until(sim, "ego", 30.0) == hits
    if hits:
        assert sim.collision_info("ego").object_name == "Harbour bridge"
    else:
        assert sim.vessel_state("ego").eta_n[0] > 215.0  # out the other side


def test_bow_into_the_quay(harbour_world):
    # Quay face at y = -190 (x in [-100, 100]): head west from y = -175.
    sim = Simulator(harbour_world.scene, [VesselSpec("ego", "milliampere", (0.0, -175.0, -math.pi / 2))],
                    physics_dt=0.02)  # fmt: skip
    sim.set_controls("ego", *FULL)
    assert _run_until(sim, "ego", 30.0)
    info = sim.collision_info("ego")
    assert info.object_name == "Main quay" and info.semantic == SemanticClass.QUAY_WALL
    assert info.position_n[1] == pytest.approx(-190.0, abs=0.6)


def test_grounding_on_the_shoal(harbour_world):
    # Shoal (0.3..2 m) x in [-250, -150], y in [100, 200]; the 10 m area south of it. Go north at y = 150.
    scene = harbour_world.scene
    assert scene.depth_at(np.array([-270.0, 150.0])) > 5.0
    sim = Simulator(scene, [VesselSpec("ego", "milliampere", (-280.0, 150.0, 0.0))], physics_dt=0.02)
    draft = sim.vessel_params("ego").draft_m
    assert draft > 0.3  # deeper than the shoal
    sim.set_controls("ego", *FULL)
    assert _run_until(sim, "ego", 40.0)
    info = sim.collision_info("ego")
    assert info.object_name == "seabed"
    assert -255.0 < info.position_n[0] < -248.0


HAVE_EGL = egl_available()


@pytest.mark.skipif(not HAVE_EGL, reason="no EGL/OpenGL 3.3 context on this machine")
def test_buoy_colours_in_the_camera_image(harbour_world):
    from asvsim.sensors.camera.sensor import SEG_OBJECT_OFFSET, CameraSensor

    scene = harbour_world.scene
    # Red port buoy at (-50, 60), green starboard buoy at (-50, 120): look north from between them.
    sim = Simulator(scene, [VesselSpec("ego", "milliampere", (-85.0, 90.0, 0.0))], physics_dt=0.05)
    cams = CameraSensor(width=256, height=144)
    sim.attach_sensor("ego", cams)
    d = cams.capture(sim, "ego", "front_center", image_types=(0, 5))
    objs = sim.all_objects()
    seen = {}
    for name in ("Port 1", "Starboard 1"):
        k = next(i for i, o in enumerate(objs) if o.name == name)
        mask = d.ids == k + SEG_OBJECT_OFFSET
        assert mask.sum() >= 10, f"{name} not in view"
        seen[name] = d.rgb[mask].astype(float).mean(axis=0)
    r, g = seen["Port 1"], seen["Starboard 1"]
    assert r[0] > 1.5 * r[1] and r[0] > 1.5 * r[2]  # red
    assert g[1] > 1.5 * g[0] and g[1] > 1.2 * g[2]  # green
    # the port buoy is left of the bow, the starboard buoy right of it (IALA A, heading north)
    cols = {n: np.nonzero(d.ids == next(i for i, o in enumerate(objs) if o.name == n) + SEG_OBJECT_OFFSET)[1].mean()
            for n in seen}  # fmt: skip
    assert cols["Port 1"] < 128 < cols["Starboard 1"]
