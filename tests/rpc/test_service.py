"""The ASVSim methods through our client against a real server on 127.0.0.1."""

from __future__ import annotations

import json
import math
import socket
import threading
import time

import imageio.v3 as iio
import msgpack
import numpy as np
import pytest
from rpc_wire import field, keys, typed
from state_diff import state_diff

import asvsim.client as airsim
from asvsim.rpc import protocol

UNKNOWN_VEHICLE = (
    "Vehicle API for 'Nope' is not available. This could either because this is "
    "simulation-only API or this vehicle does not exist"
)


def client_for(served) -> airsim.VesselClient:
    return airsim.VesselClient(port=served.address[1], timeout_value=30)


def raw_call(served, method: str, params: list) -> list:
    """One request over a fresh socket; the answer as typed wire values (see rpc_wire)."""
    with socket.create_connection(served.address, timeout=10) as sock:
        sock.sendall(protocol.pack_request(1, method, params))
        data = b""
        while True:
            data += sock.recv(1 << 20)
            try:
                msgpack.unpackb(data)
                break
            except (msgpack.ExtraData, ValueError):
                continue
    return typed(data)


def test_connection_and_plain_methods(served):
    c = client_for(served)
    c.confirmConnection()
    assert c.ping() is True
    assert c.getServerVersion() == 3 and c.getMinRequiredClientVersion() == 3
    assert c.listVehicles() == ["Drone1"]
    assert json.loads(c.getSettingsString())["Vehicles"]["Drone1"]["VehicleType"] == "MilliAmpere"
    assert c.isApiControlEnabled() is False
    c.enableApiControl(True)
    assert c.isApiControlEnabled("Drone1") is True
    assert c.armDisarm(True) is True
    assert c.simIsPause() is True  # lockstep starts paused
    assert c.simRunConsoleCommand("quit") is False  # nothing is ever run


def test_vessel_state_wire_dump_matches_the_struct_table(served):
    answer = raw_call(served, "getVesselState", [""])
    assert answer[0] == ("uint", 1) and answer[2] == ("nil", None)
    state = answer[3]
    assert keys(state) == ["speed", "kinematics_estimated", "timestamp"]
    assert field(state, "speed")[0] == "f32"
    assert field(state, "timestamp")[0] == "uint" and field(state, "timestamp")[1] > 1_600_000_000 * 10**9
    kin = field(state, "kinematics_estimated")
    assert keys(kin) == [
        "position",
        "orientation",
        "linear_velocity",
        "angular_velocity",
        "linear_acceleration",
        "angular_acceleration",
    ]
    assert keys(field(kin, "orientation")) == ["w_val", "x_val", "y_val", "z_val"]
    assert all(v[0] == "f32" for _, v in field(kin, "position"))


def test_controls_drive_the_vessel_and_time_is_exact(served):
    c = client_for(served)
    s0 = c.getVesselState()
    c.setVesselControls("", airsim.VesselControls([1.0, 1.0], [0.5, 0.5]))
    c.simContinueForTime(5.0)
    s1 = c.getVesselState()
    assert s1.timestamp - s0.timestamp == 5_000_000_000
    assert c.simIsPause() is True
    v = s1.kinematics_estimated.linear_velocity
    assert s1.kinematics_estimated.position.x_val > 0.5 and abs(s1.kinematics_estimated.position.y_val) < 1e-3
    assert math.isclose(s1.speed, math.hypot(v.x_val, v.y_val), rel_tol=1e-5)
    c.simContinueForFrames(7)
    assert c.getVesselState().timestamp - s1.timestamp == 70_000_000  # one frame = one 0.01 s step


def test_realtime_clock_runs_and_pauses(served_factory):
    s = served_factory(clock="realtime", clock_speed=4.0)
    c = client_for(s)
    assert c.simIsPause() is False
    t0 = c.getVesselState().timestamp
    time.sleep(0.5)
    t1 = c.getVesselState().timestamp
    assert (t1 - t0) / 1e9 > 0.5  # 4x real time: well above the 0.5 s of wall time
    c.simPause(True)
    t2 = c.getVesselState().timestamp
    time.sleep(0.2)
    assert c.getVesselState().timestamp == t2
    c.simContinueForTime(0.25)
    assert c.getVesselState().timestamp - t2 == 250_000_000
    assert c.simIsPause() is True
    c.simPause(False)
    time.sleep(0.2)
    assert c.getVesselState().timestamp > t2 + 250_000_000


def test_legacy_matlab_controls_are_honoured(served):
    c = client_for(served)
    controls = airsim.VesselControls()
    controls.rudder_thrust = 1.0
    controls.rudder_angle = 0.5
    c.setVesselControls("", controls)
    c.simContinueForTime(3.0)
    assert c.getVesselState().speed > 0.3


def test_thrust_outside_range_is_clipped_like_the_original(served):
    c = client_for(served)
    c.setVesselControls("", airsim.VesselControls(5.0, 0.5))
    st = served.service.sim.vessel_state("Drone1")
    assert np.all(st.thrust_cmd == 1.0)


def test_disturbance_current_moves_the_vessel_east(served):
    c = client_for(served)
    c.setDisturbanceControls("", airsim.DisturbanceControls(0.0, 0.0, 0.5, math.pi / 2))
    c.simContinueForTime(20.0)
    p = c.getVesselState().kinematics_estimated.position
    assert p.y_val > 2.0 and abs(p.x_val) < 0.5 * p.y_val


def test_bad_requests_answer_errors_and_change_nothing(served):
    c = client_for(served)
    c.setVesselControls("", airsim.VesselControls(0.3, 0.5))
    c.simAddObstacle(airsim.Pose(airsim.Vector3r(5000, 0, 0), airsim.Quaternionr()), 50, "boat")
    before = served.service.state_snapshot()
    nan_q = airsim.Quaternionr(math.nan, 0, 0, 0)
    cases = [
        (lambda: c.getVesselState("Nope"), UNKNOWN_VEHICLE),
        (lambda: c.setVesselControls("Nope", airsim.VesselControls(1, 0.5)), UNKNOWN_VEHICLE),
        (lambda: c.setVesselControls("", airsim.VesselControls(math.nan, 0.5)), "must be a finite number"),
        (lambda: c.setVesselControls("", airsim.VesselControls(0.5, math.inf)), "must be a finite number"),
        (lambda: c.client.call("setVesselControls", "", {"thruster_forces": [0.1] * 11}), "at most 10"),
        (lambda: c.client.call("setVesselControls", "", [1, 2]), "std::bad_cast"),
        (lambda: c.client.call("setVesselControls", 5, {}), "std::bad_cast: vehicle_name must be a string"),
        (lambda: c.client.call("setVesselControls", ""), "Expected: 2, got: 1"),
        (lambda: c.client.call("setDisturbanceControls", "", {"wind_force": "strong"}), "std::bad_cast"),
        (lambda: c.getLidarData("NoSuchLidar"), "No lidar with name NoSuchLidar exist on vehicle"),
        (lambda: c.getImuData("x"), "No IMU with name x exist on vehicle"),
        (lambda: c.getBarometerData(), "No barometer with name  exist on vehicle"),
        (lambda: c.simContinueForTime(-1.0), "seconds must be a finite number"),
        (
            lambda: c.client.call("simSetVehiclePose", airsim.Pose(), "yes", ""),
            "std::bad_cast: ignore_collision must be a bool",
        ),
        (lambda: c.simListSceneObjects("("), "not a valid regular expression"),
        (lambda: c.generatePortTerrain("port", 1, 0), "length (number of segments) must be in"),
        (lambda: c.client.call("moveByVelocityAsync", 1, 2, 3, 4), "could not find function"),
        # range limits; the obstacle at the origin would draw a random position first
        (
            lambda: c.simAddObstacle(airsim.Pose(airsim.Vector3r(0, 0, 0), nan_q), 0, "buoy"),
            "pose.orientation must be finite",
        ),
        (
            lambda: c.simAddObstacle(airsim.Pose(airsim.Vector3r(1e9, 0, 0), airsim.Quaternionr()), 0, "buoy"),
            "pose.position must be within +-1e+08 cm",
        ),
        (lambda: c.simAddObstacle(airsim.Pose(), 1e6, "boat"), "speed must be in [-100000, 100000] cm/s"),
        (
            lambda: c.simSetVehiclePose(airsim.Pose(airsim.Vector3r(2e6, 0, 0), airsim.Quaternionr()), True),
            "pose.position must be within +-1e+06 m",
        ),
        (
            lambda: c.simSetObjectPose("NPCSpawn_0", airsim.Pose(airsim.Vector3r(0, 0, 0), nan_q)),
            "pose.orientation must be finite",
        ),
        (
            lambda: c.simSetObjectPose("Drone1", airsim.Pose(airsim.Vector3r(math.inf, 0, 0), airsim.Quaternionr())),
            "pose.position must be finite",
        ),
        (
            lambda: c.setDisturbanceControls("", airsim.DisturbanceControls(2e7, 0, 0, 0)),
            "controls.wind_force must be in [-1e+07, 1e+07] N",
        ),
        (
            lambda: c.setDisturbanceControls("", airsim.DisturbanceControls(0, 0, 25.0, 0)),
            "controls.current_velocity must be in [-10, 10] m/s",
        ),
        (
            lambda: c.setDisturbanceControls("", airsim.DisturbanceControls(0, math.nan, 0, 0)),
            "controls.wind_angle must be a finite number",
        ),
        (lambda: c.simSetWind(airsim.Vector3r(0, 101, 0)), "wind must be finite with a speed <= 100 m/s"),
        (lambda: c.simSetWind(airsim.Vector3r(math.nan, 0, 0)), "wind must be finite"),
        (lambda: c.getLocation(airsim.Vector2r(math.nan, 0)), "initial_location must be finite"),
        (lambda: c.getGoal(airsim.Vector2r(1e300, 0), 1), "initial_location must be finite"),
        (lambda: c.generatePortTerrain("port", 1, 5, -30, 30, 0, 5000), "mind, maxd (segment length, cm)"),
        (lambda: c.generatePortTerrain("port", 1, 5, 30, -30, 3000, 5000), "mina, maxa (turn per segment, deg)"),
        (lambda: c.simGetCameraInfo("nocam"), "Camera with name nocam was not found on vehicle Drone1"),
        (lambda: c.simGetImages([airsim.ImageRequest("0", 0)], "Nope"), UNKNOWN_VEHICLE),
        (lambda: c.client.call("simGetImages", [{"camera_name": 4}], ""), "std::bad_cast: requests[0].camera_name"),
        (lambda: c.simContinueForFrames(10**8), "frames must be an integer in [0, 10000000]"),
        (lambda: c.client.call("simPause", 1), "std::bad_cast: is_paused must be a bool"),
    ]
    for call, message in cases:
        with pytest.raises(airsim.RpcError) as info:
            call()
            pytest.fail(f"no error for the case expecting {message!r}")
        assert message in str(info.value), (message, str(info.value))
        assert str(info.value).startswith("rpclib: ")
    diff = state_diff(before, served.service.state_snapshot())
    assert diff is None, diff
    assert c.ping()


def test_sensors(served):
    c = client_for(served)
    first = c.getLidarData("lidar1")  # the scan taken at start, before the first step
    assert len(first.point_cloud) == 3 * 450
    c.setVesselControls("", airsim.VesselControls(1.0, 0.5))
    c.simContinueForTime(6.0)  # GNSS accuracy converges (eph < 3D-fix threshold) within ~4 s
    lidar = c.getLidarData()  # "" = the first lidar
    assert len(lidar.point_cloud) == 3 * 450 and len(lidar.groundtruth) == 450
    assert set(lidar.groundtruth) <= {"out_of_range", "Drone1"}
    assert lidar.pose.position.z_val == pytest.approx(-3.2)
    gps = c.getGpsData("Gps")
    assert gps.is_valid is True and gps.gnss.fix_type == 3
    state = c.getVesselState()
    assert gps.gnss.velocity.x_val == pytest.approx(state.kinematics_estimated.linear_velocity.x_val, abs=0.1)
    assert gps.gnss.geo_point.latitude > 47.641468  # moved north of the OriginGeopoint
    imu = c.getImuData("Imu")
    assert imu.linear_acceleration.z_val == pytest.approx(-9.80665, abs=1e-3)
    assert keys(raw_call(served, "getGpsData", ["", ""])[3]) == ["time_stamp", "gnss", "is_valid"]
    geo = field(field(raw_call(served, "getGpsData", ["", ""])[3], "gnss"), "geo_point")
    assert [v[0] for _, v in geo] == ["f64", "f64", "f32"]


def test_obstacles_collisions_and_object_poses(served):
    c = client_for(served)
    assert c.simAddObstacle(airsim.Pose(airsim.Vector3r(1500, 0, 0), airsim.Quaternionr()), 0, "buoy") is True
    assert c.simAddObstacle(airsim.Pose(airsim.Vector3r(0, 5000, 0), airsim.Quaternionr()), 100) is True
    assert c.simListSceneObjects("BuoySpawn_.*") == ["BuoySpawn_0"]
    buoy = c.simGetObjectPose("BuoySpawn_0")
    assert (buoy.position.x_val, buoy.position.y_val) == pytest.approx((15.0, 0.0))
    ue = c.simGetObjectPose("BuoySpawn_0", False)
    assert ue.position.x_val == pytest.approx(1500.0)
    assert math.isnan(c.simGetObjectPose("nothing").position.x_val)
    c.setVesselControls("", airsim.VesselControls(1.0, 0.5))
    hit = None
    for _ in range(40):
        c.simContinueForTime(0.5)
        info = c.simGetCollisionInfo()
        if info.has_collided:
            hit = info
            break
    assert hit is not None and hit.object_name == "BuoySpawn_0"
    assert hit.impact_point.x_val > 5.0
    boat = c.simGetObjectPose("NPCSpawn_0")
    assert boat.position.y_val == pytest.approx(50.0) and boat.position.x_val > 0.5  # 1 m/s north


def test_obstacle_special_cases_random_position_and_heading_towards_the_start(served):
    c = client_for(served)
    special = airsim.Quaternionr(1.0, 1.0, 1.0, 1.0)
    spots = []
    for _ in range(20):
        assert c.simAddObstacle(airsim.Pose(airsim.Vector3r(0, 0, 0), special), 0, "boat") is True
    for k in range(20):
        pose = c.simGetObjectPose(f"NPCSpawn_{k}", False)  # Unreal frame, cm
        x, y = pose.position.x_val / 100.0, pose.position.y_val / 100.0
        assert -100.0 <= x <= 100.0 and -100.0 <= y <= 100.0  # position (0,0,0): random in [-100, 100] m
        yaw = airsim.to_eularian_angles(pose.orientation)[2]
        bearing = math.atan2(-2.0 - y, 41.0 - x)  # towards Unreal (4100, -200) cm
        assert abs(math.remainder(yaw - bearing, 2 * math.pi)) <= math.pi / 2 + 1e-5
        spots.append((round(x, 3), round(y, 3)))
    assert len(set(spots)) == 20
    # an ordinary pose is taken as it is (cm, yaw)
    c.simAddObstacle(airsim.Pose(airsim.Vector3r(2500, -700, 0), airsim.to_quaternion(0, 0, 1.0)), 0, "boat")
    pose = c.simGetObjectPose("NPCSpawn_20", False)
    assert (pose.position.x_val, pose.position.y_val) == pytest.approx((2500.0, -700.0))
    assert airsim.to_eularian_angles(pose.orientation)[2] == pytest.approx(1.0, abs=1e-5)


def test_collision_flag_is_cleared_on_read(served):
    c = client_for(served)
    c.simAddObstacle(airsim.Pose(airsim.Vector3r(600, 0, 0), airsim.Quaternionr()), 0, "buoy")
    c.setVesselControls("", airsim.VesselControls(1.0, 0.5))
    c.simContinueForTime(8.0)
    c.setVesselControls("", airsim.VesselControls(0.0, 0.5))
    first = c.simGetCollisionInfo()
    assert first.has_collided is True
    assert c.simGetCollisionInfo().has_collided is False


def test_camera_info_pose_is_the_mount_carried_by_the_vessel(served):
    c = client_for(served)
    c.simSetVehiclePose(airsim.Pose(airsim.Vector3r(10, -20, 0), airsim.to_quaternion(0, 0, math.pi / 2)), True)
    back = c.simGetCameraInfo("4")  # back_center: x = -0.45 * 5 m, 2 m above the water, looking aft
    assert (back.pose.position.x_val, back.pose.position.y_val, back.pose.position.z_val) == pytest.approx(
        (10.0, -20.0 - 2.25, -2.0), abs=1e-5
    )
    pitch, roll, yaw = airsim.to_eularian_angles(back.pose.orientation)
    assert (pitch, roll) == pytest.approx((0.0, 0.0), abs=1e-6)
    assert math.remainder(yaw + math.pi / 2, 2 * math.pi) == pytest.approx(0.0, abs=1e-6)  # heading 90 + 180 deg
    down = c.simGetCameraInfo("bottom_center")
    assert airsim.to_eularian_angles(down.pose.orientation)[0] == pytest.approx(-math.pi / 2, abs=1e-3)


def test_vehicle_pose_round_trip_and_reset(served):
    c = client_for(served)
    c.simSetVehiclePose(airsim.Pose(airsim.Vector3r(10, -20, 0), airsim.to_quaternion(0, 0, 0.5)), True)
    p = c.simGetVehiclePose()
    assert (p.position.x_val, p.position.y_val) == pytest.approx((10.0, -20.0))
    assert airsim.to_eularian_angles(p.orientation)[2] == pytest.approx(0.5, abs=1e-6)
    c.simContinueForTime(1.0)
    t_before = c.getVesselState().timestamp
    c.reset()
    s = c.getVesselState()
    assert (s.kinematics_estimated.position.x_val, s.kinematics_estimated.position.y_val) == (0.0, 0.0)
    assert s.timestamp >= t_before  # stamps stay monotonic over a reset
    kin = c.simGetGroundTruthKinematics()
    assert kin.position.x_val == 0.0
    env = c.simGetGroundTruthEnvironment()
    assert env.geo_point.latitude == pytest.approx(47.641468) and env.gravity.z_val == pytest.approx(9.80665)
    assert c.getHomeGeoPoint().longitude == pytest.approx(-122.140165)


def test_port_generation_and_goals(served_factory):
    s = served_factory(scenario="port")
    c = client_for(s)
    assert c.generatePortTerrain("port", 7, 6, -30, 30, 3000, 5000) is False  # before activateGeneration
    assert c.getGoal(airsim.Vector2r(0, 0), 1) == [{"x_val": 0.0, "y_val": 0.0}] * 3
    assert c.activateGeneration(False) is True
    assert c.generatePortTerrain("port", -464588337, 6, -30, 30, 3000, 5000) is True
    port = s.service.port
    assert port.segments == 6
    goal = c.getGoal(airsim.Vector2r(0, 0), 1)  # relative to the vessel at the channel entrance
    d = math.hypot(goal[0]["x_val"], goal[0]["y_val"])
    assert 30.0 - 1e-3 <= d <= 50.0 + 1e-3
    gate = math.hypot(goal[1]["x_val"] - goal[2]["x_val"], goal[1]["y_val"] - goal[2]["y_val"])
    assert gate > 5.0
    assert c.getGoal(airsim.Vector2r(0, 0), 99) == c.getGoal(airsim.Vector2r(0, 0), 0)  # unreachable: (0,0)
    absolute, relative = c.getLocation(airsim.Vector2r(1.0, 2.0))
    assert relative["x_val"] == pytest.approx(absolute["x_val"] - 1.0)
    assert c.getVesselState().kinematics_estimated.position.x_val == 0.0  # NED origin = channel entrance
    names = c.simListInstanceSegmentationObjects()
    assert names[:2] == ["Sky", "Water"] and "Drone1" in names
    cmap = c.simGetInstanceSegmentationColorMap()
    assert len(cmap) == len(names) and (cmap[0].x_val, cmap[1].z_val) == (255.0, 127.0)


def test_images(served):
    c = client_for(served)
    responses = c.simGetImages(
        [
            airsim.ImageRequest("4", airsim.ImageType.Scene, False, False),
            airsim.ImageRequest("4", airsim.ImageType.Segmentation, False, True),
            airsim.ImageRequest("0", airsim.ImageType.DepthVis, True),
            airsim.ImageRequest("nocam", airsim.ImageType.Scene),
        ]
    )
    rgb, seg, depth, missing = responses
    assert (rgb.width, rgb.height) == (64, 48) and len(rgb.image_data_uint8) == 64 * 48 * 3
    assert isinstance(rgb.image_data_uint8, bytes) and rgb.message == ""
    png = iio.imread(seg.image_data_uint8, extension=".png")
    assert png.shape == (48, 64, 3)
    assert len(depth.image_data_float) == 64 * 48 and depth.image_data_uint8 == b""
    assert 0.0 <= min(depth.image_data_float) and max(depth.image_data_float) <= 1.0
    assert missing.message == "camera is not set" and missing.image_data_uint8 == b""
    one = c.simGetImage("0", airsim.ImageType.Scene)
    assert one[:8] == b"\x89PNG\r\n\x1a\n"
    info = c.simGetCameraInfo("4")
    assert info.fov == pytest.approx(90.0)
    wire = raw_call(
        served,
        "simGetImages",
        [[{"camera_name": "4", "image_type": 0, "pixels_as_float": False, "compress": False}], ""],
    )
    assert field(wire[3][0], "image_data_uint8")[0] == "bin"
    with pytest.raises(airsim.RpcError, match="at most 64 image requests"):
        c.client.call("simGetImages", [airsim.ImageRequest("4", 0)] * 65, "")


def test_images_from_several_connections_while_the_scene_grows(served):
    # GL contexts belong to one thread; each connection has its own, and new obstacles grow the
    # dynamic vertex buffer: rendering must still work from every connection.
    for k in range(3):
        c = client_for(served)
        for j in range(8 * k):
            c.simAddObstacle(airsim.Pose(airsim.Vector3r(1000 + 300 * j, 300 * k, 0), airsim.Quaternionr()), 0, "x")
        (rgb,) = c.simGetImages([airsim.ImageRequest("0", airsim.ImageType.Scene, False, False)])
        assert rgb.message == "" and len(rgb.image_data_uint8) == 64 * 48 * 3
        c.close()


def test_oversized_image_requests_are_refused(served_factory):
    settings = json.loads(json.dumps(__import__("conftest").RL_SETTINGS))
    settings["CameraDefaults"]["CaptureSettings"][0].update(Width=4096, Height=4096)
    c = client_for(served_factory(settings))
    with pytest.raises(airsim.RpcError, match="at most 16777216 per call"):
        c.simGetImages([airsim.ImageRequest("0", 0), airsim.ImageRequest("4", 0)])
    assert c.ping()


def test_several_clients_at_once(served_factory):
    s = served_factory(clock="realtime", clock_speed=10.0)
    errors: list[BaseException] = []

    def work(k: int) -> None:
        try:
            c = client_for(s)
            for _ in range(50):
                assert c.getVesselState().timestamp > 0
                c.setVesselControls("", airsim.VesselControls(0.2 * k, 0.5))
            c.close()
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    bad = client_for(s)
    for _ in range(20):  # a misbehaving fourth client does not disturb them
        with pytest.raises(airsim.RpcError):
            bad.getVesselState("Nope")
    for t in threads:
        t.join()
    assert not errors
