"""LiDAR: `LidarCfg` (config), `Lidar` (the Embree ray-cast sensor), `LidarData` (one revolution).

Modules: `config` (the one validation), `pattern` (scan pattern, a pure function of the config),
`sensor` (`Lidar`), `data` (`LidarData`, the AirSim wire form `AirSimLidarData`), `prism` (the 2.5-D
backend for extruded worlds, `PrismLidar`, tested against the Embree LiDAR).
"""

from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.data import AirSimLidarData, LidarData
from asvsim.sensors.lidar.prism import PrismLidar
from asvsim.sensors.lidar.sensor import Lidar

__all__ = ["AirSimLidarData", "Lidar", "LidarCfg", "LidarData", "PrismLidar"]
