"""`asvsim serve` as a real process with no settings file: the default set-up of the issue."""

from __future__ import annotations

import json
import signal

import pytest
from serve_process import serve

import asvsim.client as airsim

CAMERAS = ["front_center", "front_right", "front_left", "bottom_center", "back_center"]


@pytest.fixture
def serve_process(tmp_path):
    """`asvsim serve --port 0 --clock lockstep` in an empty folder: (process, host, port, folder, banner)."""
    with serve(["--port", "0", "--clock", "lockstep"], tmp_path) as (proc, host, port, banner):
        yield proc, host, port, tmp_path, banner


def test_serve_without_settings_gives_the_default_vessel(serve_process):
    proc, host, port, folder, banner = serve_process
    assert host == "127.0.0.1"  # loopback unless told otherwise
    assert "MilliAmpere" in banner and "'port'" in banner and "clock lockstep" in banner
    c = airsim.VesselClient(port=port, timeout_value=60)
    c.confirmConnection()
    assert c.listVehicles() == ["MilliAmpere"]
    assert json.loads(c.getSettingsString())["SimMode"] == "Vessel"
    c.setVesselControls("MilliAmpere", airsim.VesselControls(0.6, 0.5))
    c.simContinueForTime(2.0)
    lidar = c.getLidarData("Lidar1", "MilliAmpere")
    assert len(lidar.point_cloud) % 3 == 0 and len(lidar.point_cloud) >= 3
    assert c.getGpsData("Gps", "MilliAmpere").time_stamp > 0
    assert c.getImuData("Imu", "MilliAmpere").time_stamp > 0
    for name in CAMERAS:
        assert c.simGetCameraInfo(name, "MilliAmpere").fov > 0
    with pytest.raises(airsim.RpcError, match="No lidar with name Lidar2 exist on vehicle"):
        c.getLidarData("Lidar2", "MilliAmpere")
    assert c.getVesselState("MilliAmpere").speed > 0.1
    c.close()
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=20) == 0
    assert list(folder.iterdir()) == []  # serving wrote no file
