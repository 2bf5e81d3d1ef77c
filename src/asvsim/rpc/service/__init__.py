"""The ASVSim RPC methods over one `asvsim.sim.Simulator` (reference `asvsim-rpc-api.md` §2).

`VesselService` owns the simulator, its lock and its clock; `bind(server)` registers every method
under its ASVSim name with its exact arity. Handlers check argument types like msgpack-c (a mismatch
answers ``std::bad_cast: ...``), convert units only here at the wire (NED metres relative to the
player start, Unreal centimetres and degrees where the original takes them, nanosecond stamps),
and never leave the simulation half-changed: a rejected call changes nothing.

Frames on the wire:
* "NED" = world NED shifted so that the player start (the scenario's start pose) is the origin,
  as AirSim's local NED frame; axes are the world's (not rotated with the start heading).
* "UE" (simAddObstacle, simGetObjectPose with ned=false) = world x/y in centimetres, z up.

Layout (one module per seam; `VesselService` joins the method groups):

| module | what |
|---|---|
| `common` | constants (limits), `ServeConfig`, wire helpers, `server_version_string` |
| `core` | `ServiceCore`: construction from the settings, sensors, clock hooks, snapshot, helpers |
| `session` | connection, API control, arming, settings, no-op Unreal features |
| `timing` | reset, pause, lockstep advances |
| `vessels` | vessel state, controls, disturbances, wind, poses, collisions, ground truth |
| `world` | added obstacles, port generation, goals, object poses and names, segmentation list |
| `sensors` | LiDAR, GNSS, IMU readings (and the sensors asvsim does not model) |
| `cameras` | images and camera info through one `CameraSensor` per vessel |
"""

from __future__ import annotations

from typing import Any

from asvsim.rpc.server import MethodError, RpcServer, method_arity
from asvsim.rpc.service.cameras import CameraMethods
from asvsim.rpc.service.common import (
    GRAVITY,
    MAX_CURRENT_MPS,
    MAX_IMAGE_PIXELS,
    MAX_OBSTACLES,
    MAX_POSITION_M,
    MAX_WIND_FORCE_N,
    MAX_WIND_MPS,
    MIN_CLIENT_VERSION,
    SERVER_VERSION,
    ServeConfig,
    server_version_string,
)
from asvsim.rpc.service.sensors import SensorMethods
from asvsim.rpc.service.session import SessionMethods
from asvsim.rpc.service.timing import TimeMethods
from asvsim.rpc.service.vessels import VesselMethods
from asvsim.rpc.service.world import WorldMethods

__all__ = [
    "GRAVITY", "MAX_CURRENT_MPS", "MAX_IMAGE_PIXELS", "MAX_OBSTACLES", "MAX_POSITION_M", "MAX_WIND_FORCE_N",
    "MAX_WIND_MPS", "MIN_CLIENT_VERSION", "SERVER_VERSION", "ServeConfig", "VesselService", "server_version_string",
]  # fmt: skip


class VesselService(SessionMethods, TimeMethods, VesselMethods, WorldMethods, SensorMethods, CameraMethods):
    """The RPC methods; see the module docstring. Thread-safe (one lock around the simulator)."""

    METHODS = (
        "ping", "getServerVersion", "getMinRequiredClientVersion", "enableApiControl", "isApiControlEnabled",
        "armDisarm", "reset", "simPause", "simIsPaused", "simContinueForTime", "simContinueForFrames",
        "getVesselState", "setVesselControls", "setDisturbanceControls", "simAddObstacle", "activateGeneration",
        "generatePortTerrain", "getGoal", "getRelLocation", "getLidarData", "getGpsData", "getImuData",
        "getBarometerData", "getMagnetometerData", "getDistanceSensorData", "simGetImages", "simGetImage",
        "simGetCameraInfo", "simGetCollisionInfo", "simGetVehiclePose", "simSetVehiclePose", "simGetObjectPose",
        "simSetObjectPose", "simListSceneObjects", "simListInstanceSegmentationObjects",
        "simGetInstanceSegmentationColorMap", "simGetGroundTruthKinematics", "simGetGroundTruthEnvironment",
        "listVehicles", "getSettingsString", "simSetWind", "getHomeGeoPoint", "simPrintLogMessage",
        "simEnableWeather", "simSetWeatherParameter", "simSetTimeOfDay", "simRunConsoleCommand",
    )  # fmt: skip

    def bind(self, server: RpcServer) -> None:
        """Register every method (its Python method of the same name) on `server`.

        Once the simulation has failed (`failure`), every call answers with that failure as an
        rpclib-style error.
        """
        for name in self.METHODS:
            method = getattr(self, name)
            server.bind(name, self._guarded(method), arity=method_arity(method))

    def _guarded(self, method: Any) -> Any:
        def call(*args: Any) -> Any:
            if self.failure is not None:
                raise MethodError(self.failure)
            return method(*args)

        return call
