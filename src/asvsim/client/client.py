"""`VehicleClient` / `VesselClient`: ASVSim's Python API over asvsim's msgpack-RPC transport.

Method names, argument order and return types follow the ASVSim client (reference
`asvsim-rpc-api.md` §2): e.g. ``setVesselControls(vehicle_name, controls)`` takes the vehicle name
first, ``getGoal(initial_location, distance)`` sends ``(distance, location)`` on the wire, and
``getGoal`` / ``getLocation`` return raw lists of ``{"x_val", "y_val"}`` dicts.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from asvsim.client.types import (
    BarometerData,
    CameraInfo,
    CollisionInfo,
    DistanceSensorData,
    DisturbanceControls,
    EnvironmentState,
    GeoPoint,
    GpsData,
    ImageResponse,
    ImuData,
    KinematicsState,
    LidarData,
    MagnetometerData,
    Pose,
    Vector2r,
    Vector3r,
    VesselControls,
    VesselState,
)
from asvsim.rpc.transport import RpcTransport

CLIENT_VERSION = 3
MIN_REQUIRED_SERVER_VERSION = 3


class VehicleClient:
    """The base API (simulation control, sensors, cameras, objects).

    Args:
        ip: server address ("" = 127.0.0.1).
        port: server port.
        timeout_value: seconds to wait for one answer (0 = forever).
    """

    def __init__(self, ip: str = "", port: int = 41451, timeout_value: float = 3600) -> None:
        self.client = RpcTransport(ip or "127.0.0.1", port, timeout=timeout_value)

    def close(self) -> None:
        """Close the connection."""
        self.client.close()

    # ---- connection and simulation control -----------------------------------------------------

    def reset(self) -> None:
        """Reset the simulation to its start (vessels, traffic, clock)."""
        self.client.call("reset")

    def ping(self) -> bool:
        """True when the server answers."""
        return self.client.call("ping")

    @staticmethod
    def getClientVersion() -> int:
        """The API version of this client."""
        return CLIENT_VERSION

    @staticmethod
    def getMinRequiredServerVersion() -> int:
        """The oldest server API version this client works with."""
        return MIN_REQUIRED_SERVER_VERSION

    def getServerVersion(self) -> int:
        """The server's API version."""
        return self.client.call("getServerVersion")

    def getMinRequiredClientVersion(self) -> int:
        """The oldest client API version the server works with."""
        return self.client.call("getMinRequiredClientVersion")

    def confirmConnection(self) -> None:
        """Ping the server and compare versions (prints as the original does)."""
        if self.ping():
            print("Connected!")
        else:
            print("Ping returned false!")
        server_ver = self.getServerVersion()
        client_min = self.getMinRequiredClientVersion()
        print(
            f"Client Ver:{CLIENT_VERSION} (Min Req: {client_min}), "
            f"Server Ver:{server_ver} (Min Req: {MIN_REQUIRED_SERVER_VERSION})"
        )
        if server_ver < MIN_REQUIRED_SERVER_VERSION or CLIENT_VERSION < client_min:
            print("Client and server versions do not match; some calls may fail.")
        print("")

    def enableApiControl(self, is_enabled: bool, vehicle_name: str = "") -> None:
        """Hand the vehicle to (True) or take it from (False) the API."""
        self.client.call("enableApiControl", bool(is_enabled), vehicle_name)

    def isApiControlEnabled(self, vehicle_name: str = "") -> bool:
        """Whether the API controls the vehicle."""
        return self.client.call("isApiControlEnabled", vehicle_name)

    def armDisarm(self, arm: bool, vehicle_name: str = "") -> bool:
        """Arm (True) or disarm the vehicle; True when accepted."""
        return self.client.call("armDisarm", bool(arm), vehicle_name)

    def simPause(self, is_paused: bool) -> None:
        """Pause (True) or resume (False) the simulation clock."""
        self.client.call("simPause", bool(is_paused))

    def simIsPause(self) -> bool:
        """Whether the simulation clock is paused."""
        return self.client.call("simIsPaused")

    simIsPaused = simIsPause

    def simContinueForTime(self, seconds: float) -> None:
        """Run `seconds` of simulated time, then pause (asvsim returns when that time has run)."""
        self.client.call("simContinueForTime", float(seconds))

    def simContinueForFrames(self, frames: int) -> None:
        """Run `frames` physics steps, then pause."""
        self.client.call("simContinueForFrames", int(frames))

    def getHomeGeoPoint(self, vehicle_name: str = "") -> GeoPoint:
        """The geodetic origin of the scenario (degrees, metres)."""
        return GeoPoint.from_msgpack(self.client.call("getHomeGeoPoint", vehicle_name))

    def listVehicles(self) -> list[str]:
        """Names of every vehicle in the simulation."""
        return self.client.call("listVehicles")

    def getSettingsString(self) -> str:
        """The settings.json text the server runs with."""
        return self.client.call("getSettingsString")

    def simSetWind(self, wind: Vector3r) -> None:
        """Set the wind velocity for every vessel, NED m/s (the direction the air moves)."""
        self.client.call("simSetWind", wind)

    def simSetTimeOfDay(
        self,
        is_enabled: bool,
        start_datetime: str = "",
        is_start_datetime_dst: bool = False,
        celestial_clock_speed: float = 1,
        update_interval_secs: float = 60,
        move_sun: bool = True,
    ) -> None:
        """Accepted for compatibility (asvsim has no sun); the arguments follow AirSim's."""
        self.client.call(
            "simSetTimeOfDay",
            is_enabled,
            start_datetime,
            is_start_datetime_dst,
            celestial_clock_speed,
            update_interval_secs,
            move_sun,
        )

    def simEnableWeather(self, enable: bool) -> None:
        """Accepted for compatibility (asvsim has no weather rendering)."""
        self.client.call("simEnableWeather", enable)

    def simSetWeatherParameter(self, param: int, val: float) -> None:
        """Accepted for compatibility (asvsim has no weather rendering)."""
        self.client.call("simSetWeatherParameter", param, val)

    def simPrintLogMessage(self, message: str, message_param: str = "", severity: int = 0) -> None:
        """Print a message in the server's log."""
        self.client.call("simPrintLogMessage", message, message_param, severity)

    def simRunConsoleCommand(self, command: str) -> bool:
        """Unreal console commands do not exist in asvsim: nothing runs and the answer is False."""
        return self.client.call("simRunConsoleCommand", command)

    # ---- cameras -------------------------------------------------------------------------------

    def simGetImages(self, requests: list[Any], vehicle_name: str = "") -> list[ImageResponse]:
        """Images of several `ImageRequest` s in one call."""
        raw = self.client.call("simGetImages", requests, vehicle_name)
        return [ImageResponse.from_msgpack(r) for r in raw]

    def simGetImage(
        self, camera_name: Any, image_type: int, vehicle_name: str = "", annotation_name: str = ""
    ) -> bytes | None:
        """PNG bytes of one image, or None when the camera gave nothing."""
        result = self.client.call("simGetImage", str(camera_name), int(image_type), vehicle_name, annotation_name)
        if result in ("", b"", "\0", b"\0"):
            return None
        return result

    def simGetCameraInfo(self, camera_name: Any, vehicle_name: str = "") -> CameraInfo:
        """Pose, field of view (deg) and projection matrix of a camera."""
        return CameraInfo.from_msgpack(self.client.call("simGetCameraInfo", str(camera_name), vehicle_name))

    def simSetCameraPose(self, camera_name: Any, pose: Pose, vehicle_name: str = "") -> None:
        """Set a camera's pose relative to the vehicle (NED m, quaternion)."""
        self.client.call("simSetCameraPose", str(camera_name), pose, vehicle_name)

    def simSetCameraFov(self, camera_name: Any, fov_degrees: float, vehicle_name: str = "") -> None:
        """Set a camera's horizontal field of view, degrees."""
        self.client.call("simSetCameraFov", str(camera_name), float(fov_degrees), vehicle_name)

    def simListInstanceSegmentationObjects(self) -> list[str]:
        """Names of every object of the instance segmentation, in object-index order."""
        return self.client.call("simListInstanceSegmentationObjects")

    def simGetInstanceSegmentationColorMap(self) -> list[Vector3r]:
        """The segmentation colour (RGB 0-255 in x, y, z) of every object index."""
        return [Vector3r.from_msgpack(v) for v in self.client.call("simGetInstanceSegmentationColorMap")]

    def simListInstanceSegmentationPoses(self, ned: bool = True, only_visible: bool = False) -> list[Pose]:
        """Poses of the segmentation objects (NED when `ned`; only the visible ones when `only_visible`)."""
        return [Pose.from_msgpack(p) for p in self.client.call("simListInstanceSegmentationPoses", ned, only_visible)]

    @staticmethod
    def simGetSegmentationColorMap() -> np.ndarray:
        """The instance-segmentation colour of object i is row i (the server's colouring)."""
        from asvsim.client.utils import segmentation_colormap

        return segmentation_colormap()

    # ---- vehicle and objects -------------------------------------------------------------------

    def simGetVehiclePose(self, vehicle_name: str = "") -> Pose:
        """The vehicle's pose (NED m, orientation quaternion)."""
        return Pose.from_msgpack(self.client.call("simGetVehiclePose", vehicle_name))

    def simSetVehiclePose(self, pose: Pose, ignore_collision: bool, vehicle_name: str = "") -> None:
        """Teleport the vehicle to `pose` (NED m, quaternion)."""
        self.client.call("simSetVehiclePose", pose, bool(ignore_collision), vehicle_name)

    def simGetObjectPose(self, object_name: str, ned: bool = True) -> Pose:
        """Pose of a scene object by name (NED when `ned`); a NaN pose when there is none."""
        return Pose.from_msgpack(self.client.call("simGetObjectPose", object_name, ned))

    def simSetObjectPose(self, object_name: str, pose: Pose, teleport: bool = True) -> bool:
        """Move a vessel or an added obstacle (NED m); False for fixed scene geometry."""
        return self.client.call("simSetObjectPose", object_name, pose, teleport)

    def simListSceneObjects(self, name_regex: str = ".*") -> list[str]:
        """Names of the scene objects that match the regular expression."""
        return self.client.call("simListSceneObjects", name_regex)

    def simGetCollisionInfo(self, vehicle_name: str = "") -> CollisionInfo:
        """The latched last collision of the vehicle; reading it clears the flag (as the original)."""
        return CollisionInfo.from_msgpack(self.client.call("simGetCollisionInfo", vehicle_name))

    def simGetGroundTruthKinematics(self, vehicle_name: str = "") -> KinematicsState:
        """The vehicle's true kinematics (pose, twist, accelerations; NED, SI)."""
        return KinematicsState.from_msgpack(self.client.call("simGetGroundTruthKinematics", vehicle_name))

    def simGetGroundTruthEnvironment(self, vehicle_name: str = "") -> EnvironmentState:
        """The environment at the vehicle (position, gravity, air pressure, temperature, density)."""
        return EnvironmentState.from_msgpack(self.client.call("simGetGroundTruthEnvironment", vehicle_name))

    # ---- sensors -------------------------------------------------------------------------------

    def getLidarData(self, lidar_name: str = "", vehicle_name: str = "") -> LidarData:
        """The LiDAR's latest scan in AirSim's layout (flat point cloud, pose, segmentation)."""
        return LidarData.from_msgpack(self.client.call("getLidarData", lidar_name, vehicle_name))

    def getImuData(self, imu_name: str = "", vehicle_name: str = "") -> ImuData:
        """The last IMU sample (orientation, angular velocity rad/s, linear acceleration m/s^2)."""
        return ImuData.from_msgpack(self.client.call("getImuData", imu_name, vehicle_name))

    def getGpsData(self, gps_name: str = "", vehicle_name: str = "") -> GpsData:
        """The last GNSS fix (geodetic position, NED velocity)."""
        return GpsData.from_msgpack(self.client.call("getGpsData", gps_name, vehicle_name))

    def getBarometerData(self, barometer_name: str = "", vehicle_name: str = "") -> BarometerData:
        """Barometer reading (asvsim models no barometer: the server answers an error naming it)."""
        return BarometerData.from_msgpack(self.client.call("getBarometerData", barometer_name, vehicle_name))

    def getMagnetometerData(self, magnetometer_name: str = "", vehicle_name: str = "") -> MagnetometerData:
        """Magnetometer reading (asvsim models no magnetometer: the server answers an error naming it)."""
        return MagnetometerData.from_msgpack(self.client.call("getMagnetometerData", magnetometer_name, vehicle_name))

    def getDistanceSensorData(self, distance_sensor_name: str = "", vehicle_name: str = "") -> DistanceSensorData:
        """Distance-sensor reading (asvsim models none: the server answers an error naming it)."""
        return DistanceSensorData.from_msgpack(
            self.client.call("getDistanceSensorData", distance_sensor_name, vehicle_name)
        )


class VesselClient(VehicleClient):
    """ASVSim's vessel API on top of `VehicleClient`."""

    def getVesselState(self, vehicle_name: str = "") -> VesselState:
        """The vessel's state: kinematics and its actuator commands."""
        return VesselState.from_msgpack(self.client.call("getVesselState", vehicle_name))

    def setVesselControls(self, vehicle_name: str = "", controls: VesselControls | None = None) -> None:
        """Send thruster commands; note the vehicle name comes first (as in ASVSim)."""
        self.client.call("setVesselControls", vehicle_name, controls if controls is not None else VesselControls(0, 0))

    def setDisturbanceControls(self, vehicle_name: str = "", controls: DisturbanceControls | None = None) -> None:
        """Set wind and current on the vessel; note the vehicle name comes first (as in ASVSim)."""
        self.client.call(
            "setDisturbanceControls",
            vehicle_name,
            controls if controls is not None else DisturbanceControls(0, 0),
        )

    def simAddObstacle(self, pose: Pose, speed: float = 1000.0, obstacle_name: str = "") -> bool:
        """Spawn a moving boat (or a buoy when `obstacle_name` is "buoy"); pose in UE cm, speed cm/s."""
        return self.client.call("simAddObstacle", pose, float(speed), obstacle_name)

    def activateGeneration(self, landscape: bool = False) -> bool:
        """Switch procedural port generation on (needed before `generatePortTerrain`)."""
        return self.client.call("activateGeneration", bool(landscape))

    def generatePortTerrain(
        self,
        type: str = "",
        seed: int = -464588337,
        length: int = 10,  # noqa: A002
        mina: float = -45.0,
        maxa: float = 45.0,
        mind: float = 3000.0,
        maxd: float = 6000.0,
    ) -> bool:
        """Generate a port channel: angles in degrees, segment lengths in cm, `length` segments."""
        return self.client.call(
            "generatePortTerrain",
            type,
            int(seed),
            int(length),
            float(mina),
            float(maxa),
            float(mind),
            float(maxd),
        )

    def getGoal(self, initial_location: Vector2r, distance: int = 12) -> list[dict[str, float]]:
        """[goal, left, right] of section `distance`, metres relative to `initial_location`."""
        return self.client.call("getGoal", int(distance), initial_location)

    def getLocation(self, initial_location: Vector2r) -> list[dict[str, float]]:
        """[absolute, relative] location of the vessel (m)."""
        return self.client.call("getRelLocation", initial_location)
