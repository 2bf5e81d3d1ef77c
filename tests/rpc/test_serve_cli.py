"""`asvsim serve` as a real process with no settings file: the default set-up of the issue."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time

import pytest

import asvsim.client as airsim

CAMERAS = ["front_center", "front_right", "front_left", "bottom_center", "back_center"]


@pytest.fixture
def serve_process(tmp_path):
    """`asvsim serve --port 0 --clock lockstep` started in an empty folder; yields (process, port, folder)."""
    cmd = [sys.executable, "-m", "asvsim.cli.main", "serve", "--port", "0", "--clock", "lockstep"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        line = ""
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if "serving" in line or proc.poll() is not None:
                break
        found = re.search(r" on (\S+):(\d+) ", line)
        assert found, (line, proc.poll(), proc.stderr.read() if proc.poll() is not None else "")
        yield proc, found.group(1), int(found.group(2)), tmp_path, line
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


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
