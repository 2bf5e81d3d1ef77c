"""Wire structs: key order and types against the reference's struct table, lenient decoding."""

from __future__ import annotations

import math

import pytest
from rpc_wire import field, keys, typed

from asvsim.rpc import protocol, structs

# (struct, expected keys in order, expected wire tag of scalar fields) from reference §1.4
TABLE = [
    (structs.Vector2r(), ["x_val", "y_val"], {"x_val": "f32", "y_val": "f32"}),
    (structs.Vector3r(), ["x_val", "y_val", "z_val"], {"x_val": "f32", "y_val": "f32", "z_val": "f32"}),
    (structs.Quaternionr(), ["w_val", "x_val", "y_val", "z_val"], {"w_val": "f32"}),
    (structs.Pose(), ["position", "orientation"], {}),
    (
        structs.GeoPoint(1.0, 2.0, 3.0),
        ["latitude", "longitude", "altitude"],
        {"latitude": "f64", "longitude": "f64", "altitude": "f32"},
    ),
    (
        structs.KinematicsState(),
        [
            "position",
            "orientation",
            "linear_velocity",
            "angular_velocity",
            "linear_acceleration",
            "angular_acceleration",
        ],
        {},
    ),
    (
        structs.EnvironmentState(),
        ["position", "geo_point", "gravity", "air_pressure", "temperature", "air_density"],
        {"air_pressure": "f32", "temperature": "f32", "air_density": "f32"},
    ),
    (
        structs.CollisionInfo(time_stamp=5),
        [
            "has_collided",
            "penetration_depth",
            "time_stamp",
            "normal",
            "impact_point",
            "position",
            "object_name",
            "object_id",
        ],
        {
            "has_collided": "bool",
            "penetration_depth": "f32",
            "time_stamp": "uint",
            "object_name": "str",
            "object_id": "int",
        },
    ),
    (
        structs.ImageResponse(image_data_uint8=b"\x01\x02"),
        [
            "image_data_uint8",
            "image_data_float",
            "camera_position",
            "camera_name",
            "camera_orientation",
            "time_stamp",
            "message",
            "pixels_as_float",
            "compress",
            "width",
            "height",
            "image_type",
            "annotation_name",
        ],
        {
            "image_data_uint8": "bin",
            "camera_name": "str",
            "time_stamp": "uint",
            "pixels_as_float": "bool",
            "width": "uint",
        },
    ),
    (structs.LidarData(), ["time_stamp", "point_cloud", "groundtruth", "pose"], {"time_stamp": "uint"}),
    (structs.ImuData(), ["time_stamp", "orientation", "angular_velocity", "linear_acceleration"], {}),
    (
        structs.GnssReport(),
        ["geo_point", "eph", "epv", "velocity", "fix_type", "time_utc"],
        {"eph": "f32", "epv": "f32", "fix_type": "uint", "time_utc": "uint"},
    ),
    (structs.GpsData(), ["time_stamp", "gnss", "is_valid"], {"is_valid": "bool"}),
    (structs.BarometerData(), ["time_stamp", "altitude", "pressure", "qnh"], {"qnh": "f32"}),
    (structs.MagnetometerData(), ["time_stamp", "magnetic_field_body", "magnetic_field_covariance"], {}),
    (
        structs.DistanceSensorData(),
        ["time_stamp", "distance", "min_distance", "max_distance", "relative_pose"],
        {"distance": "f32"},
    ),
    (structs.CameraInfo(), ["pose", "fov", "proj_mat"], {"fov": "f32"}),
    (structs.VesselState(), ["speed", "kinematics_estimated", "timestamp"], {"speed": "f32", "timestamp": "uint"}),
    (
        structs.DisturbanceControls(),
        ["wind_force", "wind_angle", "current_velocity", "current_angle"],
        {"wind_force": "f32"},
    ),
]


@pytest.mark.parametrize("value,order,tags", TABLE, ids=[type(t[0]).__name__ for t in TABLE])
def test_key_order_and_scalar_types_match_the_reference(value, order, tags):
    tree = typed(protocol.pack(value))
    assert keys(tree) == order
    for name, tag in tags.items():
        assert field(tree, name)[0] == tag, name


def test_nested_structs_keep_their_order_and_float32():
    tree = typed(protocol.pack(structs.VesselState(speed=1.5)))
    kin = field(tree, "kinematics_estimated")
    assert keys(field(kin, "orientation")) == ["w_val", "x_val", "y_val", "z_val"]
    assert field(field(kin, "orientation"), "w_val") == ("f32", 1.0)
    assert field(tree, "speed") == ("f32", 1.5)


def test_lidar_point_cloud_is_f32_array_and_labels_are_str():
    data = structs.LidarData(time_stamp=10**18, point_cloud=[1.0, 2.0, 3.0], groundtruth=("Boat_1",))
    tree = typed(protocol.pack(data))
    assert field(tree, "point_cloud") == [("f32", 1.0), ("f32", 2.0), ("f32", 3.0)]
    assert field(tree, "groundtruth") == [("str", "Boat_1")]
    assert field(tree, "time_stamp") == ("uint", 10**18)
    # the rpclib empty-vector workaround: no scan yet = [0.0]
    assert field(typed(protocol.pack(structs.LidarData())), "point_cloud") == [("f32", 0.0)]


def test_decoding_is_by_key_and_lenient_like_msgpack_c():
    pose = structs.Pose.from_wire({"orientation": {"x_val": 0, "y_val": 0, "z_val": 1, "w_val": 0}, "extra": 3})
    assert pose.position == structs.Vector3r()
    assert (pose.orientation.w_val, pose.orientation.z_val) == (0.0, 1.0)
    req = structs.ImageRequest.from_wire({"camera_name": b"4", "image_type": 5})
    assert req == structs.ImageRequest(camera_name="4", image_type=5, compress=True)
    with pytest.raises(structs.WireTypeError, match="std::bad_cast: r.image_type must be an integer"):
        structs.ImageRequest.from_wire({"image_type": 5.0}, "r")
    with pytest.raises(structs.WireTypeError, match="must be a bool"):
        structs.ImageRequest.from_wire({"compress": 1})
    with pytest.raises(structs.WireTypeError, match="must be a number"):
        structs.Vector3r.from_wire({"x_val": True})
    with pytest.raises(structs.WireTypeError, match="a map"):
        structs.Pose.from_wire([1, 2])


def test_vessel_controls_as_the_repo_client_sends_them():
    wire = {"MAX_THRUSTER_COUNT": 10, "thruster_forces": [1, 1] + [0.0] * 8, "thruster_angles": [0.5, 0.5] + [0.0] * 8}
    c = structs.VesselControls.from_wire(wire)
    assert c.thruster_forces[:3] == (1.0, 1.0, 0.0) and len(c.thruster_forces) == 10
    short = structs.VesselControls.from_wire({"thruster_forces": [0.3], "thruster_angles": [0.5, 0.4]})
    assert short.thruster_forces == (0.3,) + (0.0,) * 9
    assert short.thruster_angles == (0.5, 0.4) + (0.0,) * 8
    legacy = structs.VesselControls.from_wire(
        {
            "MAX_THRUSTER_COUNT": 10,
            "thruster_forces": [0.0] * 10,
            "thruster_angles": [0.0] * 10,
            "rudder_thrust": 0.8,
            "rudder_angle": 0.5,
        }
    )
    assert legacy.thruster_forces == (0.8,) * 10 and legacy.thruster_angles == (0.5,) * 10
    with pytest.raises(structs.WireTypeError, match="at most 10"):
        structs.VesselControls.from_wire({"thruster_forces": [0.1] * 11})
    for bad in (math.nan, math.inf):
        with pytest.raises(ValueError, match=r"thruster_angles\[1\] must be a finite number"):
            structs.VesselControls.from_wire({"thruster_angles": [0.5, bad]})
    with pytest.raises(ValueError, match="wind_force must be a finite"):
        structs.DisturbanceControls.from_wire({"wind_force": math.inf})


def test_quaternion_yaw_round_trip():
    for yaw in (-3.0, -1.0, 0.0, 0.7, 3.1):
        q = structs.Quaternionr.from_euler(0.0, 0.0, yaw)
        assert math.isclose(q.yaw(), yaw, abs_tol=1e-12)
        assert math.isclose(q.w_val**2 + q.z_val**2, 1.0)
