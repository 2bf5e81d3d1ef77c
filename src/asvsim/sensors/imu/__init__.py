"""IMU: `ImuCfg` (config), `Imu` (sensor), `ImuData` (a sample)."""

from asvsim.sensors.imu.config import ImuCfg
from asvsim.sensors.imu.data import ImuData
from asvsim.sensors.imu.sensor import Imu

__all__ = ["Imu", "ImuCfg", "ImuData"]
