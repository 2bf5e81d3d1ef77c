"""asvsim.sensors: LiDAR, marine radar, GNSS and IMU, each a config / sensor / data triple.

| sensor | config | sensor | data |
|---|---|---|---|
| LiDAR | `LidarCfg` (`lidar_cfg`) | `Lidar` (`lidar`) | `LidarData`, `AirSimLidarData` (`lidar_data`) |
| radar | `RadarCfg`, `ClutterCfg` (`radar_cfg`) | `Radar` (`radar`) | `RadarData` (`radar_data`), `RadarDetections` |
| GNSS | `GnssCfg`, `GeoOrigin` (`gnss_cfg`) | `Gnss` (`gnss`) | `GnssData`, `GnssFixType` (`gnss_data`) |
| IMU | `ImuCfg` (`imu_cfg`) | `Imu` (`imu`) | `ImuData` (`imu_data`) |
| camera | `CameraConfig` (`camera_cfg`) | `CameraSensor`, `CameraRig` (`camera`) | `CameraData` (`camera_data`) |

The camera's `ImageType` lives in `camera_cfg`, a sensor update's `CameraCaptures` in `camera_data`.
Every sensor has `name`, `update_period_s`, `reset()`, `update(sim, vessel_name, t)` (the
`asvsim.sim.Sensor` protocol), a simulator-free `measure(...)` and `data` (the last output).
Pure parts: `lidar_pattern.scan_pattern(cfg)`, `radar_psf` (PSF renderers), `radar_clutter`
(GIT sigma0, K-distribution), `radar_asvsim.simulate_psf` (the original image), `raycast`
(Embree casters), `frames` (mounts, poses, quaternions), `factory` (the one path from AirSim
settings blocks, scenario tables and Python configs to sensors), `config_check` (the reader and
error type every config's validation uses). Frames: world NED, body x forward
y starboard z down; SI units inside, AirSim units only in the `from_airsim_settings` builders.
"""

from asvsim.sensors.camera import (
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
from asvsim.sensors.gnss import Gnss
from asvsim.sensors.gnss_cfg import GeoOrigin, GnssCfg
from asvsim.sensors.gnss_data import GnssData, GnssFixType
from asvsim.sensors.imu import Imu
from asvsim.sensors.imu_cfg import ImuCfg
from asvsim.sensors.imu_data import ImuData
from asvsim.sensors.lidar import Lidar
from asvsim.sensors.lidar_cfg import LidarCfg
from asvsim.sensors.lidar_data import AirSimLidarData, LidarData
from asvsim.sensors.lidar_pattern import scan_pattern
from asvsim.sensors.radar import Radar
from asvsim.sensors.radar_cfg import ClutterCfg, RadarCfg
from asvsim.sensors.radar_data import RadarData
from asvsim.sensors.radar_detect import RadarDetections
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
