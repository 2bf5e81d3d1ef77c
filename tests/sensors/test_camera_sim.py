"""CameraSensor on a running Simulator: sees the other vessels, follows the vessel, labels match."""

from __future__ import annotations

import numpy as np
import pytest

from asvsim.sensors.camera.render import egl_available
from asvsim.sensors.camera.sensor import SEG_OBJECT_OFFSET, CameraSensor
from asvsim.sim.simulator import Simulator

HAVE_EGL = egl_available()

pytestmark = pytest.mark.skipif(not HAVE_EGL, reason="no EGL/OpenGL 3.3 context on this machine")


def test_camera_sensor_on_simulator():
    sim = Simulator.from_scenario("lake")
    names = sim.vessel_names
    ego = names[0]
    cams = CameraSensor(width=128, height=96, capture_on_update=True, update_period_s=0.5)
    sim.attach_sensor(ego, cams)
    sim.step(1)
    assert set(cams.data) == {"front_center", "front_right", "front_left", "bottom_center", "back_center"}
    d = cams.data["front_center"]
    assert d.rgb.shape == (96, 128, 3) and d.ids.shape == (96, 128)
    objs = sim.all_objects()
    seg = cams.segmentation_names(sim)
    assert seg[:2] == ["Sky", "Water"] and seg[2:] == [o.name for o in objs]
    assert int(d.ids.max()) < len(seg)
    # bottom camera looks down onto the own hull's deck (its object index in all_objects)
    own = [i for i, o in enumerate(objs) if o.name == ego][0]
    bottom = cams.data["bottom_center"]
    assert bottom.ids[48, 64] == own + SEG_OBJECT_OFFSET
    st = sim.vessel_state(ego)
    np.testing.assert_allclose(
        d.view.position_n[:2],
        st.eta_n[:2] + 0.4 * sim.vessel_params(ego).length_m * np.array([np.cos(st.eta_n[2]), np.sin(st.eta_n[2])]),
        atol=1e-9,
    )
    on_demand = cams.capture(sim, ego, "4", image_types=(1,))
    assert on_demand.camera_name == "back_center" and on_demand.rgb is None and on_demand.depth_planar is not None
