"""Regressions found by running ASVSim's own scripts against `asvsim serve` (issue 12, section 5).

Each test drives the real server on 127.0.0.1 with the published `cosysairsim` client.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

cosysairsim = pytest.importorskip("cosysairsim")
pytest.importorskip("msgpackrpc")


@pytest.fixture
def published(served):
    client = cosysairsim.VehicleClient(port=served.address[1], timeout_value=30)
    yield client
    client.client.close()


def _cloud(client) -> np.ndarray:
    """What ASVSim's RL environments do with a scan: reshape the flat cloud to (N, 3)."""
    data = client.getLidarData("lidar1", "Drone1")
    return np.array(data.point_cloud, dtype=np.float32).reshape(-1, 3)


def test_a_lidar_scan_is_there_at_start_and_right_after_reset(served, published):
    c = published
    assert _cloud(c).shape == (450, 3)  # before the first step: the scan taken at start
    c.simContinueForTime(1.5)
    for _ in range(3):  # lockstep: no step between reset and the read
        c.reset()
        assert _cloud(c).shape == (450, 3)
        c.simContinueForTime(0.05)


def test_a_lidar_scan_is_there_right_after_reset_on_the_realtime_clock(served_factory):
    s = served_factory(clock="realtime")
    c = cosysairsim.VehicleClient(port=s.address[1], timeout_value=30)
    try:
        for _ in range(20):
            c.reset()
            assert _cloud(c).shape == (450, 3)
    finally:
        c.client.close()


SEGMENTATION_SETTINGS = {
    "SettingsVersion": 2.0,
    "SimMode": "Vessel",
    "CameraDefaults": {"CaptureSettings": [{"ImageType": 5, "Width": 256, "Height": 144, "FOV_Degrees": 90}]},
    "Vehicles": {"Drone1": {"VehicleType": "MilliAmpere"}},
}


def test_segmentation_paints_object_i_with_row_i_of_the_clients_colormap(served_factory):
    s = served_factory(settings=SEGMENTATION_SETTINGS)
    c = cosysairsim.VehicleClient(port=s.address[1], timeout_value=30)
    try:
        cmap = np.asarray(c.simGetSegmentationColorMap())  # the client's own colormap.npy
        # 13 buoys 25 m ahead of the bow camera, 6 deg apart: each one in view, none hidden.
        for bearing_deg in range(-36, 37, 6):
            b = math.radians(bearing_deg)
            pose = cosysairsim.Pose(
                cosysairsim.Vector3r(2500.0 * math.cos(b), 2500.0 * math.sin(b), 0.0),
                cosysairsim.Quaternionr(0.0, 0.0, 0.0, 1.0),
            )
            assert c.client.call("simAddObstacle", pose, 0.0, "buoy") is True
        names = c.client.call("simListInstanceSegmentationObjects")
        buoys = [i for i, n in enumerate(names) if n.startswith("BuoySpawn_")]
        assert len(buoys) == 13 and min(buoys) < 8 < max(buoys)
        (resp,) = c.simGetImages([cosysairsim.ImageRequest("0", cosysairsim.ImageType.Segmentation, False, False)])
        img = np.frombuffer(resp.image_data_uint8, np.uint8).reshape(resp.height, resp.width, 3)
        colours = {tuple(int(v) for v in px) for px in img.reshape(-1, 3)}
        allowed = {tuple(int(v) for v in cmap[i]) for i in range(len(names))}
        assert colours <= allowed  # every pixel is the colour of some object index
        for i in buoys:
            assert tuple(cmap[i]) in colours, (i, names[i], cmap[i])
        water = tuple(cmap[names.index("Water")])
        assert water in colours and tuple(cmap[names.index("Sky")]) in colours
        # each buoy where its bearing from the camera puts it: column W/2 + f tan(bearing),
        # f = (W/2) / tan(FOV/2), the camera looking north from the bow
        cam = resp.camera_position
        f = resp.width / 2 / math.tan(math.radians(45.0))
        for k, i in enumerate(buoys):
            cols = np.nonzero(np.all(img == cmap[i], axis=-1))[1]
            b = math.radians(-36 + 6 * k)
            tan_b = (25.0 * math.sin(b) - cam.y_val) / (25.0 * math.cos(b) - cam.x_val)
            expected = resp.width / 2 + f * tan_b
            assert abs(cols.mean() - expected) < 3.0, (names[i], cols.mean(), expected)
    finally:
        c.client.close()
