"""ASVSim-compatible Python client for ``asvsim serve``.

Replace ``import cosysairsim as airsim`` by ``import asvsim.client as airsim`` and an ASVSim
script talks to ``asvsim serve``.

Offers `VesselClient` (and `VehicleClient`), the value types (`VesselControls`,
`DisturbanceControls`, `Vector3r`, `Pose`, `ImageRequest`, ...) and the helpers of the original's
``utils``. Errors from the server raise `RpcError` (``str(err)`` is rpclib's message).

This package is what users import. Its modules mirror the original package's (``client``,
``types``, ``utils``), so ``from cosysairsim.types import Pose`` becomes
``from asvsim.client.types import Pose``. The server side and the msgpack-RPC transport under
`VesselClient` live in `asvsim.rpc`.
"""

from asvsim.client.client import VehicleClient, VesselClient
from asvsim.client.types import (
    BarometerData,
    CameraInfo,
    CollisionInfo,
    DistanceSensorData,
    DisturbanceControls,
    EnvironmentState,
    GeoPoint,
    GnssFixType,
    GnssReport,
    GpsData,
    ImageRequest,
    ImageResponse,
    ImageType,
    ImuData,
    KinematicsState,
    LidarData,
    MagnetometerData,
    MsgpackMixin,
    Pose,
    Quaternionr,
    Vector2r,
    Vector3r,
    VesselControls,
    VesselState,
    WeatherParameter,
)
from asvsim.client.utils import (
    get_pfm_array,
    list_to_2d_float_array,
    string_to_float_array,
    string_to_uint8_array,
    to_eularian_angles,
    to_quaternion,
    write_file,
    write_png,
)
from asvsim.rpc.transport import RpcError, TransportError

__all__ = [
    "BarometerData",
    "CameraInfo",
    "CollisionInfo",
    "DisturbanceControls",
    "DistanceSensorData",
    "EnvironmentState",
    "GeoPoint",
    "GnssFixType",
    "GnssReport",
    "GpsData",
    "ImageRequest",
    "ImageResponse",
    "ImageType",
    "ImuData",
    "KinematicsState",
    "LidarData",
    "MagnetometerData",
    "MsgpackMixin",
    "Pose",
    "Quaternionr",
    "RpcError",
    "TransportError",
    "Vector2r",
    "Vector3r",
    "VehicleClient",
    "VesselClient",
    "VesselControls",
    "VesselState",
    "WeatherParameter",
    "get_pfm_array",
    "list_to_2d_float_array",
    "string_to_float_array",
    "string_to_uint8_array",
    "to_eularian_angles",
    "to_quaternion",
    "write_file",
    "write_png",
]
