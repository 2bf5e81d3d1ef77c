"""AirSim/ASVSim structs as they travel on the wire (reference `asvsim-rpc-api.md` §1.3-1.5).

Every struct is a frozen dataclass whose fields are declared in the original C++ order, each with
its wire type (``f32``, ``f64``, ``u64``, ``int``, ``bool``, ``str``, ``bin``, arrays, nested
structs). `to_wire()` builds the map in that key order with float32 where the original sends
``float`` (Matlab reads maps positionally, so the order matters). `from_wire()` decodes a received
map the way msgpack-c does: by key, unknown keys ignored, missing keys left at their default,
ints accepted for floats, floats rejected for ints, bools required for bools; a mismatch raises
`WireTypeError` whose text starts with ``std::bad_cast`` like the original's.

Units on the wire are the original's (NED metres, rad, m/s, ns stamps); the conversion from
asvsim's internal state happens in `asvsim.rpc.convert`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from asvsim.rpc.protocol import F32

MAX_THRUSTER_COUNT = 10


class WireTypeError(TypeError):
    """A received value has the wrong msgpack type (the original answers ``std::bad_cast``)."""


def _w(kind: Any, default: Any = None, factory: Any = None) -> Any:
    if factory is not None:
        return field(default_factory=factory, metadata={"wire": kind})
    return field(default=default, metadata={"wire": kind})


def _bad(what: str, expected: str, value: Any) -> WireTypeError:
    return WireTypeError(f"std::bad_cast: {what} must be {expected}, got {type(value).__name__} {value!r:.60}")


def _decode_float(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _bad(what, "a number", value)
    return float(value)


def _decode_int(value: Any, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise _bad(what, "an integer", value)
    return int(value)


def _decode_bool(value: Any, what: str) -> bool:
    if not isinstance(value, bool):
        raise _bad(what, "a bool", value)
    return value


def _decode_str(value: Any, what: str) -> str:
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if not isinstance(value, str):
        raise _bad(what, "a string", value)
    return value


def decode_value(kind: Any, value: Any, what: str) -> Any:
    """Decode one received value of wire type `kind` (see the module docstring)."""
    if kind in ("f32", "f64"):
        return _decode_float(value, what)
    if kind in ("int", "u64"):
        return _decode_int(value, what)
    if kind == "bool":
        return _decode_bool(value, what)
    if kind == "str":
        return _decode_str(value, what)
    if kind == "bin":
        if isinstance(value, str):
            return value.encode("utf-8")
        if not isinstance(value, bytes):
            raise _bad(what, "bytes", value)
        return value
    if isinstance(kind, tuple) and kind[0] == "list":
        if not isinstance(value, list):
            raise _bad(what, "an array", value)
        return tuple(decode_value(kind[1], v, f"{what}[{i}]") for i, v in enumerate(value))
    if isinstance(kind, type) and issubclass(kind, WireStruct):
        return kind.from_wire(value, what)
    raise TypeError(f"unknown wire kind {kind!r}")


def encode_value(kind: Any, value: Any) -> Any:
    """Encode one value of wire type `kind` for `asvsim.rpc.protocol.pack`."""
    if kind == "f32":
        return F32(value)
    if kind == "f64":
        return float(value)
    if kind in ("int", "u64"):
        return int(value)
    if kind == "bool":
        return bool(value)
    if kind == "str":
        return str(value)
    if kind == "bin":
        return bytes(value)
    if isinstance(kind, tuple) and kind[0] == "list":
        if kind[1] == "f32":
            return np.asarray(value, dtype=np.float32).reshape(-1)
        return [encode_value(kind[1], v) for v in value]
    if isinstance(kind, type) and issubclass(kind, WireStruct):
        return value.to_wire()
    raise TypeError(f"unknown wire kind {kind!r}")


class WireStruct:
    """Base of the wire structs: generic `to_wire` / `from_wire` driven by field metadata."""

    def to_wire(self) -> dict[str, Any]:
        """The struct as a msgpack map in the original key order."""
        return {f.name: encode_value(f.metadata["wire"], getattr(self, f.name)) for f in fields(self)}  # type: ignore[arg-type]

    @classmethod
    def from_wire(cls, value: Any, what: str = "argument") -> Any:
        """Decode a received map (lenient by key, strict on types)."""
        if not isinstance(value, dict):
            raise _bad(what, f"a map ({cls.__name__})", value)
        kwargs = {}
        for f in fields(cls):  # type: ignore[arg-type]
            if f.name in value:
                kwargs[f.name] = decode_value(f.metadata["wire"], value[f.name], f"{what}.{f.name}")
        return cls(**kwargs)


# ---- geometry -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Vector2r(WireStruct):
    """2-D vector (m)."""

    x_val: float = _w("f32", 0.0)
    y_val: float = _w("f32", 0.0)


@dataclass(frozen=True)
class Vector3r(WireStruct):
    """3-D vector in the frame the method states (NED unless said otherwise)."""

    x_val: float = _w("f32", 0.0)
    y_val: float = _w("f32", 0.0)
    z_val: float = _w("f32", 0.0)

    def as_array(self) -> np.ndarray:
        """(3,) float64."""
        return np.array([self.x_val, self.y_val, self.z_val])

    @staticmethod
    def of(v: Any) -> Vector3r:
        """From a length-3 sequence."""
        return Vector3r(float(v[0]), float(v[1]), float(v[2]))


@dataclass(frozen=True)
class Quaternionr(WireStruct):
    """Unit quaternion (w first on the wire, as the C++ struct)."""

    w_val: float = _w("f32", 1.0)
    x_val: float = _w("f32", 0.0)
    y_val: float = _w("f32", 0.0)
    z_val: float = _w("f32", 0.0)

    @staticmethod
    def from_euler(roll: float, pitch: float, yaw: float) -> Quaternionr:
        """Z-Y-X (yaw, pitch, roll) rotation, rad; yaw about NED z (down) = heading."""
        cr, sr = math.cos(roll / 2), math.sin(roll / 2)
        cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
        cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
        return Quaternionr(
            w_val=cr * cp * cy + sr * sp * sy,
            x_val=sr * cp * cy - cr * sp * sy,
            y_val=cr * sp * cy + sr * cp * sy,
            z_val=cr * cp * sy - sr * sp * cy,
        )

    def yaw(self) -> float:
        """Heading (rad) of this orientation (rotation about NED z)."""
        w, x, y, z = self.w_val, self.x_val, self.y_val, self.z_val
        return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


@dataclass(frozen=True)
class Pose(WireStruct):
    """Position and orientation."""

    position: Vector3r = _w(Vector3r, factory=Vector3r)
    orientation: Quaternionr = _w(Quaternionr, factory=Quaternionr)


@dataclass(frozen=True)
class GeoPoint(WireStruct):
    """WGS-84 latitude/longitude (deg, float64) and altitude (m, float32)."""

    latitude: float = _w("f64", 0.0)
    longitude: float = _w("f64", 0.0)
    altitude: float = _w("f32", 0.0)


@dataclass(frozen=True)
class KinematicsState(WireStruct):
    """Ground-truth kinematics in NED: m, m/s, rad/s, m/s², rad/s² (velocities in world axes)."""

    position: Vector3r = _w(Vector3r, factory=Vector3r)
    orientation: Quaternionr = _w(Quaternionr, factory=Quaternionr)
    linear_velocity: Vector3r = _w(Vector3r, factory=Vector3r)
    angular_velocity: Vector3r = _w(Vector3r, factory=Vector3r)
    linear_acceleration: Vector3r = _w(Vector3r, factory=Vector3r)
    angular_acceleration: Vector3r = _w(Vector3r, factory=Vector3r)


@dataclass(frozen=True)
class EnvironmentState(WireStruct):
    """Environment at the vehicle: position NED m, geo point, gravity m/s², Pa, K, kg/m³."""

    position: Vector3r = _w(Vector3r, factory=Vector3r)
    geo_point: GeoPoint = _w(GeoPoint, factory=GeoPoint)
    gravity: Vector3r = _w(Vector3r, factory=lambda: Vector3r(0.0, 0.0, 9.80665))
    air_pressure: float = _w("f32", 101325.0)
    temperature: float = _w("f32", 288.15)
    air_density: float = _w("f32", 1.225)


@dataclass(frozen=True)
class CollisionInfo(WireStruct):
    """Last collision (latched until read); positions NED m, stamp ns."""

    has_collided: bool = _w("bool", False)
    penetration_depth: float = _w("f32", 0.0)
    time_stamp: int = _w("u64", 0)
    normal: Vector3r = _w(Vector3r, factory=Vector3r)
    impact_point: Vector3r = _w(Vector3r, factory=Vector3r)
    position: Vector3r = _w(Vector3r, factory=Vector3r)
    object_name: str = _w("str", "")
    object_id: int = _w("int", -1)


# ---- cameras --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ImageRequest(WireStruct):
    """One image request (received)."""

    camera_name: str = _w("str", "")
    image_type: int = _w("int", 0)
    pixels_as_float: bool = _w("bool", False)
    compress: bool = _w("bool", True)
    annotation_name: str = _w("str", "")


@dataclass(frozen=True)
class ImageResponse(WireStruct):
    """One image: uint8 bytes (RGB rows top first, or PNG) or float32 values (first channel)."""

    image_data_uint8: bytes = _w("bin", b"")
    image_data_float: tuple[float, ...] | np.ndarray = _w(("list", "f32"), ())
    camera_position: Vector3r = _w(Vector3r, factory=Vector3r)
    camera_name: str = _w("str", "")
    camera_orientation: Quaternionr = _w(Quaternionr, factory=Quaternionr)
    time_stamp: int = _w("u64", 0)
    message: str = _w("str", "")
    pixels_as_float: bool = _w("bool", False)
    compress: bool = _w("bool", True)
    width: int = _w("int", 0)
    height: int = _w("int", 0)
    image_type: int = _w("int", 0)
    annotation_name: str = _w("str", "")


@dataclass(frozen=True)
class ProjectionMatrix(WireStruct):
    """4×4 projection matrix (rows)."""

    matrix: tuple[tuple[float, ...], ...] = _w(("list", ("list", "f32")), ((0.0,) * 4,) * 4)


@dataclass(frozen=True)
class CameraInfo(WireStruct):
    """Camera pose (NED), horizontal field of view (deg) and projection matrix."""

    pose: Pose = _w(Pose, factory=Pose)
    fov: float = _w("f32", 90.0)
    proj_mat: ProjectionMatrix = _w(ProjectionMatrix, factory=ProjectionMatrix)


# ---- sensors --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LidarData(WireStruct):
    """Point cloud [x,y,z,...] (m, lidar sensor frame), one label per point, sensor pose."""

    time_stamp: int = _w("u64", 0)
    point_cloud: tuple[float, ...] | np.ndarray = _w(("list", "f32"), (0.0,))
    groundtruth: tuple[str, ...] = _w(("list", "str"), ())
    pose: Pose = _w(Pose, factory=Pose)


@dataclass(frozen=True)
class ImuData(WireStruct):
    """IMU: orientation, angular velocity (rad/s, body), specific force (m/s², body)."""

    time_stamp: int = _w("u64", 0)
    orientation: Quaternionr = _w(Quaternionr, factory=Quaternionr)
    angular_velocity: Vector3r = _w(Vector3r, factory=Vector3r)
    linear_acceleration: Vector3r = _w(Vector3r, factory=Vector3r)


@dataclass(frozen=True)
class GnssReport(WireStruct):
    """GNSS fix: geo point, eph/epv (m), NED velocity (m/s), fix type, UTC time (µs since the epoch)."""

    geo_point: GeoPoint = _w(GeoPoint, factory=GeoPoint)
    eph: float = _w("f32", 0.0)
    epv: float = _w("f32", 0.0)
    velocity: Vector3r = _w(Vector3r, factory=Vector3r)
    fix_type: int = _w("int", 0)
    time_utc: int = _w("u64", 0)


@dataclass(frozen=True)
class GpsData(WireStruct):
    """GNSS sample."""

    time_stamp: int = _w("u64", 0)
    gnss: GnssReport = _w(GnssReport, factory=GnssReport)
    is_valid: bool = _w("bool", False)


@dataclass(frozen=True)
class BarometerData(WireStruct):
    """Barometer sample: altitude m, pressure Pa, qnh hPa."""

    time_stamp: int = _w("u64", 0)
    altitude: float = _w("f32", 0.0)
    pressure: float = _w("f32", 0.0)
    qnh: float = _w("f32", 0.0)


@dataclass(frozen=True)
class MagnetometerData(WireStruct):
    """Magnetometer sample (gauss, body)."""

    time_stamp: int = _w("u64", 0)
    magnetic_field_body: Vector3r = _w(Vector3r, factory=Vector3r)
    magnetic_field_covariance: tuple[float, ...] = _w(("list", "f32"), ())


@dataclass(frozen=True)
class DistanceSensorData(WireStruct):
    """Distance sensor sample (m)."""

    time_stamp: int = _w("u64", 0)
    distance: float = _w("f32", 0.0)
    min_distance: float = _w("f32", 0.0)
    max_distance: float = _w("f32", 0.0)
    relative_pose: Pose = _w(Pose, factory=Pose)


# ---- vessel structs -------------------------------------------------------------------------------


def _control_array(value: Any, what: str) -> tuple[float, ...]:
    if isinstance(value, int | float) and not isinstance(value, bool):
        values = [value] * MAX_THRUSTER_COUNT
    elif isinstance(value, list):
        values = value
    else:
        raise _bad(what, f"an array of at most {MAX_THRUSTER_COUNT} numbers", value)
    if len(values) > MAX_THRUSTER_COUNT:
        raise WireTypeError(
            f"std::bad_cast: {what} has {len(values)} elements; at most {MAX_THRUSTER_COUNT} are allowed"
        )
    out = []
    for i, v in enumerate(values):
        x = _decode_float(v, f"{what}[{i}]")
        if not math.isfinite(x):
            raise ValueError(f"{what}[{i}] must be a finite number, got {x}")
        out.append(x)
    return tuple(out) + (0.0,) * (MAX_THRUSTER_COUNT - len(out))


@dataclass(frozen=True)
class VesselControls(WireStruct):
    """Normalised thruster commands, 10 slots: force in [0, 1], angle in [0, 1] (0.5 = straight).

    Decoding is lenient where the issue asks: arrays shorter than 10 are padded with 0.0, and the
    legacy keys ``rudder_thrust`` / ``rudder_angle`` that the Matlab client sends are applied to
    every thruster. Non-finite values are rejected (`ValueError`).
    """

    thruster_forces: tuple[float, ...] = _w(("list", "f32"), (0.0,) * MAX_THRUSTER_COUNT)
    thruster_angles: tuple[float, ...] = _w(("list", "f32"), (0.0,) * MAX_THRUSTER_COUNT)

    @classmethod
    def from_wire(cls, value: Any, what: str = "controls") -> VesselControls:
        """Decode a received map: absent arrays are zeros, short ones padded with 0, rudder keys set every slot."""
        if not isinstance(value, dict):
            raise _bad(what, "a map (VesselControls)", value)
        forces = (0.0,) * MAX_THRUSTER_COUNT
        angles = (0.0,) * MAX_THRUSTER_COUNT
        if "thruster_forces" in value:
            forces = _control_array(value["thruster_forces"], f"{what}.thruster_forces")
        if "thruster_angles" in value:
            angles = _control_array(value["thruster_angles"], f"{what}.thruster_angles")
        if "rudder_thrust" in value:
            forces = _control_array(
                _decode_float(value["rudder_thrust"], f"{what}.rudder_thrust"), f"{what}.rudder_thrust"
            )
        if "rudder_angle" in value:
            angles = _control_array(
                _decode_float(value["rudder_angle"], f"{what}.rudder_angle"), f"{what}.rudder_angle"
            )
        return cls(forces, angles)


@dataclass(frozen=True)
class DisturbanceControls(WireStruct):
    """Wind force (N) and direction (rad, world), current speed (m/s) and direction (rad, world)."""

    wind_force: float = _w("f32", 0.0)
    wind_angle: float = _w("f32", 0.0)
    current_velocity: float = _w("f32", 0.0)
    current_angle: float = _w("f32", 0.0)

    FIELDS: ClassVar[tuple[str, ...]] = ("wind_force", "wind_angle", "current_velocity", "current_angle")

    @classmethod
    def from_wire(cls, value: Any, what: str = "controls") -> DisturbanceControls:
        """Decode a received map (as `WireStruct.from_wire`); a non-finite field raises ValueError."""
        out = super().from_wire(value, what)
        for name in cls.FIELDS:
            if not math.isfinite(getattr(out, name)):
                raise ValueError(f"{what}.{name} must be a finite number, got {getattr(out, name)}")
        return out


@dataclass(frozen=True)
class VesselState(WireStruct):
    """Vessel state: horizontal speed over ground (m/s), kinematics (NED), sim stamp (ns)."""

    speed: float = _w("f32", 0.0)
    kinematics_estimated: KinematicsState = _w(KinematicsState, factory=KinematicsState)
    timestamp: int = _w("u64", 0)
