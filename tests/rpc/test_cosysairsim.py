"""The published client from PyPI (`cosysairsim` 3.5.0 on rpc-msgpack) against our server.

3.5.0 has no vessel API; it calls the base methods it has (reference §7).
"""

from __future__ import annotations

import math

import pytest

cosysairsim = pytest.importorskip("cosysairsim")
msgpackrpc = pytest.importorskip("msgpackrpc")


@pytest.fixture
def published(served):
    client = cosysairsim.VehicleClient(port=served.address[1], timeout_value=30)
    yield client
    client.client.close()


def test_base_methods_of_the_published_client(served, published, capsys):
    c = published
    assert c.ping() is True
    c.confirmConnection()
    assert "Connected!" in capsys.readouterr().out
    c.enableApiControl(True, "Drone1")
    assert c.isApiControlEnabled("Drone1") is True
    assert c.simIsPause() is True
    c.simContinueForTime(2.0)
    lidar = c.getLidarData("lidar1", "Drone1")
    assert isinstance(lidar, cosysairsim.LidarData)
    assert len(lidar.point_cloud) == 1350 and isinstance(lidar.pose, cosysairsim.Pose)
    gps = c.getGpsData("Gps", "Drone1")
    assert isinstance(gps.gnss.geo_point, cosysairsim.GeoPoint)
    assert math.isclose(gps.gnss.geo_point.latitude, 47.641468, abs_tol=1e-4)
    imu = c.getImuData("Imu", "Drone1")
    assert isinstance(imu.orientation, cosysairsim.Quaternionr)
    assert imu.linear_acceleration.z_val == pytest.approx(-9.80665, abs=1e-3)
    info = c.simGetCollisionInfo("Drone1")
    assert info.has_collided is False and info.object_id == -1
    responses = c.simGetImages(
        [
            cosysairsim.ImageRequest("0", cosysairsim.ImageType.Scene, False, False),
            cosysairsim.ImageRequest("4", cosysairsim.ImageType.DepthPlanar, True, False),
        ],
        "Drone1",
    )
    rgb, depth = responses
    assert isinstance(rgb.image_data_uint8, bytes)
    assert len(rgb.image_data_uint8) == rgb.width * rgb.height * 3 == 64 * 48 * 3
    assert len(depth.image_data_float) == 64 * 48
    pose = c.simGetVehiclePose("Drone1")
    assert isinstance(pose.position, cosysairsim.Vector3r)
    c.simPause(False)
    c.simPause(True)
    t = served.service.sim.time_s
    c.simContinueForTime(0.5)
    assert served.service.sim.time_s == pytest.approx(t + 0.5)
    c.reset()
    assert served.service.sim.time_s == 0.0


def test_published_client_sees_rpclib_errors(published):
    with pytest.raises(msgpackrpc.error.RPCError) as info:
        published.getLidarData("nothing", "Drone1")
    assert "No lidar with name nothing exist on vehicle" in str(info.value)
    with pytest.raises(msgpackrpc.error.RPCError) as info:
        published.simSetLidarPose("lidar1", cosysairsim.Pose(), "Drone1")  # 3.5.0-only method
    assert "could not find function 'simSetLidarPose' with argument count 3" in str(info.value)
    assert published.ping() is True
