"""Client-side value types with ASVSim/cosysairsim's names, attributes and wire format.

Every type keeps its fields as ``*_val``-style instance attributes like the original Python
client, encodes itself as the map of its attributes in assignment order (`to_msgpack`) and is
built from a received map by `from_msgpack` (nested maps become nested types, extra keys are kept
as attributes, missing keys keep the defaults). Arithmetic works with numpy 2 (the original's
operators use ``np.sctypes``, removed in numpy 2).
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

MAX_THRUSTER_COUNT = 10


def _is_scalar(x: Any) -> bool:
    return isinstance(x, numbers.Real | np.number) and not isinstance(x, bool)


class MsgpackMixin:
    """`to_msgpack` / `from_msgpack` as the original client defines them."""

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items())
        return f"<{type(self).__name__} {fields}>"

    def to_msgpack(self, *args: Any, **kwargs: Any) -> dict[str, Any]:
        """The instance attributes in assignment order (what goes on the wire)."""
        return dict(self.__dict__)

    @classmethod
    def from_msgpack(cls, encoded: Any) -> Any:
        """Build from a received map; a value that is not a map is returned unchanged."""
        if not isinstance(encoded, dict):
            return encoded
        obj = cls()
        for key, value in encoded.items():
            if isinstance(key, bytes):
                key = key.decode("utf-8", "replace")
            current = getattr(obj, key, None)
            if isinstance(value, dict) and isinstance(current, MsgpackMixin):
                value = type(current).from_msgpack(value)
            setattr(obj, key, value)
        return obj

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and other.__dict__ == self.__dict__

    __hash__ = None  # type: ignore[assignment]


class ImageType:
    """ASVSim image types (ids as in the ASVSim repository, not PyPI cosysairsim 3.5.0)."""

    Scene = 0
    DepthPlanar = 1
    DepthPerspective = 2
    DepthVis = 3
    DisparityNormalized = 4
    Segmentation = 5
    SurfaceNormals = 6
    Infrared = 7
    OpticalFlow = 8
    OpticalFlowVis = 9
    Annotation = 10


class WeatherParameter:
    """Weather parameter ids (accepted, no effect in asvsim)."""

    Rain = 0
    Roadwetness = 1
    Snow = 2
    RoadSnow = 3
    MapleLeaf = 4
    RoadLeaf = 5
    Dust = 6
    Fog = 7
    Enabled = 8


class GnssFixType:
    """GNSS fix types."""

    GNSS_FIX_NO_FIX = 0
    GNSS_FIX_TIME_ONLY = 1
    GNSS_FIX_2D_FIX = 2
    GNSS_FIX_3D_FIX = 3


class Vector2r(MsgpackMixin):
    """2-D vector."""

    def __init__(self, x_val: float = 0.0, y_val: float = 0.0) -> None:
        self.x_val = x_val
        self.y_val = y_val

    def to_numpy_array(self) -> np.ndarray:
        """As a float32 array [x, y]."""
        return np.array([self.x_val, self.y_val], dtype=np.float32)


class Vector3r(MsgpackMixin):
    """3-D vector (NED metres unless a method says otherwise)."""

    def __init__(self, x_val: float = 0.0, y_val: float = 0.0, z_val: float = 0.0) -> None:
        self.x_val = x_val
        self.y_val = y_val
        self.z_val = z_val

    @staticmethod
    def nanVector3r() -> Vector3r:
        """A vector of NaNs."""
        return Vector3r(math.nan, math.nan, math.nan)

    def containsNan(self) -> bool:
        """True when any component is NaN."""
        return any(math.isnan(v) for v in (self.x_val, self.y_val, self.z_val))

    def __add__(self, other: Vector3r) -> Vector3r:
        return Vector3r(self.x_val + other.x_val, self.y_val + other.y_val, self.z_val + other.z_val)

    def __sub__(self, other: Vector3r) -> Vector3r:
        return Vector3r(self.x_val - other.x_val, self.y_val - other.y_val, self.z_val - other.z_val)

    def __neg__(self) -> Vector3r:
        return Vector3r(-self.x_val, -self.y_val, -self.z_val)

    def __mul__(self, k: Any) -> Vector3r:
        if not _is_scalar(k):
            raise TypeError(f"unsupported operand type(s) for *: Vector3r and {type(k).__name__}")
        return Vector3r(self.x_val * k, self.y_val * k, self.z_val * k)

    __rmul__ = __mul__

    def __truediv__(self, k: Any) -> Vector3r:
        if not _is_scalar(k):
            raise TypeError(f"unsupported operand type(s) for /: Vector3r and {type(k).__name__}")
        return Vector3r(self.x_val / k, self.y_val / k, self.z_val / k)

    def dot(self, other: Vector3r) -> float:
        """Dot product."""
        return self.x_val * other.x_val + self.y_val * other.y_val + self.z_val * other.z_val

    def cross(self, other: Vector3r) -> Vector3r:
        """Cross product self x other."""
        return Vector3r(*np.cross(self.to_numpy_array(), other.to_numpy_array()).tolist())

    def get_length(self) -> float:
        """Euclidean length."""
        return math.sqrt(self.x_val**2 + self.y_val**2 + self.z_val**2)

    def distance_to(self, other: Vector3r) -> float:
        """Euclidean distance to `other`."""
        return (self - other).get_length()

    def to_Quaternionr(self) -> Quaternionr:
        """The pure quaternion (x, y, z, 0)."""
        return Quaternionr(self.x_val, self.y_val, self.z_val, 0.0)

    def to_numpy_array(self) -> np.ndarray:
        """As a float32 array [x, y, z]."""
        return np.array([self.x_val, self.y_val, self.z_val], dtype=np.float32)

    def __iter__(self):  # noqa: ANN204
        return iter((self.x_val, self.y_val, self.z_val))


class Quaternionr(MsgpackMixin):
    """Quaternion; constructed and sent as (x, y, z, w) like the original client."""

    def __init__(self, x_val: float = 0.0, y_val: float = 0.0, z_val: float = 0.0, w_val: float = 1.0) -> None:
        self.x_val = x_val
        self.y_val = y_val
        self.z_val = z_val
        self.w_val = w_val

    @staticmethod
    def nanQuaternionr() -> Quaternionr:
        """A quaternion of NaNs."""
        return Quaternionr(math.nan, math.nan, math.nan, math.nan)

    def containsNan(self) -> bool:
        """True when any component is NaN."""
        return any(math.isnan(v) for v in (self.w_val, self.x_val, self.y_val, self.z_val))

    def __add__(self, other: Quaternionr) -> Quaternionr:
        return Quaternionr(
            self.x_val + other.x_val,
            self.y_val + other.y_val,
            self.z_val + other.z_val,
            self.w_val + other.w_val,
        )

    def __mul__(self, other: Any) -> Quaternionr:
        if _is_scalar(other):
            return Quaternionr(self.x_val * other, self.y_val * other, self.z_val * other, self.w_val * other)
        if not isinstance(other, Quaternionr):
            raise TypeError(f"unsupported operand type(s) for *: Quaternionr and {type(other).__name__}")
        a, b = self, other
        return Quaternionr(
            x_val=a.w_val * b.x_val + a.x_val * b.w_val + a.y_val * b.z_val - a.z_val * b.y_val,
            y_val=a.w_val * b.y_val - a.x_val * b.z_val + a.y_val * b.w_val + a.z_val * b.x_val,
            z_val=a.w_val * b.z_val + a.x_val * b.y_val - a.y_val * b.x_val + a.z_val * b.w_val,
            w_val=a.w_val * b.w_val - a.x_val * b.x_val - a.y_val * b.y_val - a.z_val * b.z_val,
        )

    def __truediv__(self, other: Any) -> Quaternionr:
        if _is_scalar(other):
            return Quaternionr(self.x_val / other, self.y_val / other, self.z_val / other, self.w_val / other)
        if isinstance(other, Quaternionr):
            return self * other.inverse()
        raise TypeError(f"unsupported operand type(s) for /: Quaternionr and {type(other).__name__}")

    def __sub__(self, other: Quaternionr) -> Quaternionr:
        return Quaternionr(
            self.x_val - other.x_val,
            self.y_val - other.y_val,
            self.z_val - other.z_val,
            self.w_val - other.w_val,
        )

    def dot(self, other: Quaternionr) -> float:
        """Four-component dot product."""
        return self.x_val * other.x_val + self.y_val * other.y_val + self.z_val * other.z_val + self.w_val * other.w_val

    def cross(self, other: Quaternionr) -> Quaternionr:
        """Quaternion cross product (self * other - other * self) / 2."""
        return (self * other - other * self) / 2

    def outer_product(self, other: Quaternionr) -> Quaternionr:
        """Quaternion outer product (self^-1 * other - other^-1 * self) / 2."""
        return (self.inverse() * other - other.inverse() * self) / 2

    def conjugate(self) -> Quaternionr:
        """The conjugate (-x, -y, -z, w)."""
        return Quaternionr(-self.x_val, -self.y_val, -self.z_val, self.w_val)

    def star(self) -> Quaternionr:
        """The conjugate (AirSim's name)."""
        return self.conjugate()

    def inverse(self) -> Quaternionr:
        """The inverse, conjugate / |q|^2."""
        return self.star() / self.dot(self)

    def sgn(self) -> Quaternionr:
        """The unit quaternion of the same direction."""
        return self / self.get_length()

    def get_length(self) -> float:
        """Four-component Euclidean length."""
        return math.sqrt(self.dot(self))

    def rotate(self, other: Quaternionr) -> Quaternionr:
        """Rotate a pure quaternion (vector) by this unit quaternion."""
        if not math.isclose(self.get_length(), 1.0, abs_tol=1e-6):
            raise ValueError("length of the rotating quaternion must be 1")
        return self * other * self.inverse()

    def to_numpy_array(self) -> np.ndarray:
        """As a float32 array [x, y, z, w]."""
        return np.array([self.x_val, self.y_val, self.z_val, self.w_val], dtype=np.float32)

    def __iter__(self):  # noqa: ANN204
        return iter((self.x_val, self.y_val, self.z_val, self.w_val))


class Pose(MsgpackMixin):
    """Position and orientation."""

    def __init__(self, position_val: Vector3r | None = None, orientation_val: Quaternionr | None = None) -> None:
        self.position = position_val if position_val is not None else Vector3r()
        self.orientation = orientation_val if orientation_val is not None else Quaternionr()

    @staticmethod
    def nanPose() -> Pose:
        """A pose of NaNs."""
        return Pose(Vector3r.nanVector3r(), Quaternionr.nanQuaternionr())

    def containsNan(self) -> bool:
        """True when the position or the orientation has a NaN."""
        return self.position.containsNan() or self.orientation.containsNan()

    def __iter__(self):  # noqa: ANN204
        return iter((self.position, self.orientation))


class GeoPoint(MsgpackMixin):
    """Latitude/longitude (deg) and altitude (m)."""

    def __init__(self, latitude: float = 0.0, longitude: float = 0.0, altitude: float = 0.0) -> None:
        self.latitude = latitude
        self.longitude = longitude
        self.altitude = altitude


class KinematicsState(MsgpackMixin):
    """Kinematics in NED (m, m/s, rad/s, m/s², rad/s²)."""

    def __init__(self) -> None:
        self.position = Vector3r()
        self.orientation = Quaternionr()
        self.linear_velocity = Vector3r()
        self.angular_velocity = Vector3r()
        self.linear_acceleration = Vector3r()
        self.angular_acceleration = Vector3r()


class EnvironmentState(MsgpackMixin):
    """Environment at the vehicle."""

    def __init__(self) -> None:
        self.position = Vector3r()
        self.geo_point = GeoPoint()
        self.gravity = Vector3r()
        self.air_pressure = 0.0
        self.temperature = 0.0
        self.air_density = 0.0


class CollisionInfo(MsgpackMixin):
    """Last collision (the server clears the flag when it is read)."""

    def __init__(self) -> None:
        self.has_collided = False
        self.normal = Vector3r()
        self.impact_point = Vector3r()
        self.position = Vector3r()
        self.penetration_depth = 0.0
        self.time_stamp = 0
        self.object_name = ""
        self.object_id = -1


class ImageRequest(MsgpackMixin):
    """One image request; `compress` defaults to True as in the original."""

    def __init__(
        self,
        camera_name: str = "0",
        image_type: int = ImageType.Scene,
        pixels_as_float: bool = False,
        compress: bool = True,
        annotation_name: str = "",
    ) -> None:
        self.camera_name = str(camera_name)
        self.image_type = int(image_type)
        self.pixels_as_float = bool(pixels_as_float)
        self.compress = bool(compress)
        self.annotation_name = annotation_name


class ImageResponse(MsgpackMixin):
    """One image answer: uint8 bytes (RGB, or PNG when compressed) or a list of floats."""

    def __init__(self) -> None:
        self.image_data_uint8 = b""
        self.image_data_float: list[float] = []
        self.camera_position = Vector3r()
        self.camera_name = ""
        self.camera_orientation = Quaternionr()
        self.time_stamp = 0
        self.message = ""
        self.pixels_as_float = False
        self.compress = True
        self.width = 0
        self.height = 0
        self.image_type = ImageType.Scene
        self.annotation_name = ""


class LidarData(MsgpackMixin):
    """LiDAR scan: flat [x, y, z, ...] (m, sensor frame), one label per point, sensor pose."""

    def __init__(self) -> None:
        self.point_cloud = [0.0]
        self.time_stamp = 0
        self.pose = Pose()
        self.groundtruth: list[Any] = []


class ImuData(MsgpackMixin):
    """IMU sample."""

    def __init__(self) -> None:
        self.time_stamp = 0
        self.orientation = Quaternionr()
        self.angular_velocity = Vector3r()
        self.linear_acceleration = Vector3r()


class BarometerData(MsgpackMixin):
    """Barometer sample."""

    def __init__(self) -> None:
        self.time_stamp = 0
        self.altitude = 0.0
        self.pressure = 0.0
        self.qnh = 0.0


class MagnetometerData(MsgpackMixin):
    """Magnetometer sample."""

    def __init__(self) -> None:
        self.time_stamp = 0
        self.magnetic_field_body = Vector3r()
        self.magnetic_field_covariance = 0.0


class GnssReport(MsgpackMixin):
    """GNSS fix."""

    def __init__(self) -> None:
        self.geo_point = GeoPoint()
        self.eph = 0.0
        self.epv = 0.0
        self.velocity = Vector3r()
        self.fix_type = GnssFixType.GNSS_FIX_NO_FIX
        self.time_utc = 0


class GpsData(MsgpackMixin):
    """GNSS sample."""

    def __init__(self) -> None:
        self.time_stamp = 0
        self.gnss = GnssReport()
        self.is_valid = False


class DistanceSensorData(MsgpackMixin):
    """Distance sensor sample."""

    def __init__(self) -> None:
        self.time_stamp = 0
        self.distance = 0.0
        self.min_distance = 0.0
        self.max_distance = 0.0
        self.relative_pose = Pose()


class ProjectionMatrix(MsgpackMixin):
    """4x4 projection matrix."""

    def __init__(self) -> None:
        self.matrix: list[list[float]] = []


class CameraInfo(MsgpackMixin):
    """Camera pose, field of view (deg) and projection matrix."""

    def __init__(self) -> None:
        self.pose = Pose()
        self.fov = -1.0
        self.proj_mat = ProjectionMatrix()


class VesselState(MsgpackMixin):
    """Vessel state: speed (m/s, horizontal, filled by asvsim), kinematics, timestamp (ns)."""

    def __init__(self) -> None:
        self.kinematics_estimated = KinematicsState()
        self.timestamp = 0
        self.speed = 0.0


def _slots(value: Any, name: str) -> list[float]:
    out = [0.0] * MAX_THRUSTER_COUNT
    if value is None:
        return out
    if _is_scalar(value):
        return [float(value)] * MAX_THRUSTER_COUNT
    values = list(value)
    if len(values) > MAX_THRUSTER_COUNT:
        raise ValueError(f"{name} takes at most {MAX_THRUSTER_COUNT} values, got {len(values)}")
    for i, v in enumerate(values):
        out[i] = float(v)
    return out


class VesselControls(MsgpackMixin):
    """Normalised thruster commands for up to 10 thrusters.

    `thrust` / `angle`: a scalar (all 10 slots) or a list (the first len() slots; the rest stay
    0.0 — note angle 0.0 is full deflection, 0.5 straight). Force in [0, 1], angle in [0, 1].
    """

    def __init__(self, thrust: Any = None, angle: Any = None) -> None:
        self.MAX_THRUSTER_COUNT = MAX_THRUSTER_COUNT
        self.thruster_forces = _slots(thrust, "thrust")
        self.thruster_angles = _slots(angle, "angle")


class DisturbanceControls(MsgpackMixin):
    """Wind force (N) and direction (rad, world), current speed (m/s) and direction (rad, world)."""

    def __init__(
        self,
        wind_force: float = 0.0,
        wind_angle: float = 0.0,
        current_velocity: float = 0.0,
        current_angle: float = 0.0,
    ) -> None:
        self.wind_force = wind_force
        self.wind_angle = wind_angle
        self.current_velocity = current_velocity
        self.current_angle = current_angle

    def set_wind(self, wind_force: float, wind_angle: float) -> None:
        """Set the wind (force and angle as the original's `DisturbanceControls`)."""
        self.wind_force = wind_force
        self.wind_angle = wind_angle

    def set_current(self, current_velocity: float, current_angle: float) -> None:
        """Set the current (the original sets a stray ``current_force`` here; this one does not)."""
        self.current_velocity = current_velocity
        self.current_angle = current_angle
