"""asvsim.sensors: LiDAR, marine radar, cameras, GNSS and IMU, each a config / sensor / data triple.

One subpackage per sensor, each with `config`, `sensor` and `data` modules:

| sensor | config | sensor | data | more |
|---|---|---|---|---|
| `lidar/` | `LidarCfg` | `Lidar` | `LidarData`, `AirSimLidarData` | `pattern` (scan pattern), `prism` (2.5-D backend) |
| `radar/` | `RadarCfg`, `ClutterCfg` | `Radar` | `RadarData` | `detect`, `psf`, `clutter`, `asvsim_image` |
| `camera/` | `CameraConfig`, `ImageType` | `CameraSensor`, `CameraRig` | `CameraData`, `CameraCaptures` | `render` |
| `gnss/` | `GnssCfg`, `GeoOrigin` | `Gnss` | `GnssData`, `GnssFixType` | |
| `imu/` | `ImuCfg` | `Imu` | `ImuData` | |

Every sensor has `name`, `update_period_s`, `reset()`, `update(sim, vessel_name, t)` (the
`asvsim.sim.Sensor` protocol), a simulator-free `measure(...)` and `data` (the last output).
Shared by all: `raycast` (Embree casters), `frames` (mounts, poses, quaternions), `world_view` (what
a sensor sees of the simulator), `factory` (the one path from AirSim settings blocks, scenario
tables and Python configs to sensors), `config_check` (the reader and error type every config's
validation uses), `base` (`SensorBase`). Frames: world NED, body x forward y starboard z down; SI
units inside, AirSim units only in the `from_airsim_settings` builders.
"""

from asvsim.sensors.camera.sensor import (
    CameraCaptures,
    CameraConfig,
    CameraData,
    CameraRig,
    CameraSensor,
    CaptureCfg,
    ImageType,
    default_vessel_cameras,
    segmentation_colormap,
)
from asvsim.sensors.factory import (
    sensor_cfg_from_airsim,
    sensor_cfg_from_table,
    sensor_from_airsim,
    sensor_from_cfg,
    sensor_from_table,
    sensors_from_tables,
)
from asvsim.sensors.frames import BodyPose, SensorMount
from asvsim.sensors.gnss.config import GeoOrigin, GnssCfg
from asvsim.sensors.gnss.data import GnssData, GnssFixType
from asvsim.sensors.gnss.sensor import Gnss
from asvsim.sensors.imu.config import ImuCfg
from asvsim.sensors.imu.data import ImuData
from asvsim.sensors.imu.sensor import Imu
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.data import AirSimLidarData, LidarData
from asvsim.sensors.lidar.pattern import scan_pattern
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sensors.radar.config import ClutterCfg, RadarCfg
from asvsim.sensors.radar.data import RadarData
from asvsim.sensors.radar.detect import RadarDetections
from asvsim.sensors.radar.sensor import Radar
from asvsim.sensors.raycast import MeshCaster, RayHits, SceneCaster
from asvsim.sensors.world_view import CasterCache

__all__ = [
    "AirSimLidarData", "BodyPose", "CasterCache", "ClutterCfg", "GeoOrigin", "Gnss", "GnssCfg", "GnssData",
    "GnssFixType", "Imu", "ImuCfg", "ImuData", "Lidar", "LidarCfg", "LidarData", "MeshCaster", "Radar",
    "RadarCfg", "RadarData", "RadarDetections", "RayHits", "SceneCaster", "SensorMount", "scan_pattern",
    "sensor_cfg_from_airsim", "sensor_cfg_from_table", "sensor_from_airsim", "sensor_from_cfg",
    "sensor_from_table", "sensors_from_tables",
]  # fmt: skip
__all__ += [
    "CameraCaptures", "CameraConfig", "CameraData", "CameraRig", "CameraSensor", "CaptureCfg", "ImageType",
    "default_vessel_cameras", "segmentation_colormap",
]  # fmt: skip
