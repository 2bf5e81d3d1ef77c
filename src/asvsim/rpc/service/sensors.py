"""Sensor readings: LiDAR, GNSS, IMU, and the sensors asvsim does not model.

Those (barometer, magnetometer, distance sensor) answer as a vehicle without them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from asvsim.rpc import structs
from asvsim.rpc.server import MethodError
from asvsim.rpc.service.common import (
    vec3,
    wire_arg,
)
from asvsim.rpc.service.core import ServiceCore
from asvsim.rpc.settings import SensorType


class SensorMethods(ServiceCore):
    """Sensor readings: LiDAR, GNSS, IMU; barometer, magnetometer and distance sensor answer as absent."""

    def _sensor(self, vehicle: str, sensor_type: SensorType, name: Any, label: str) -> Any:
        name = wire_arg("str", name, f"{label}_name")
        settings = self._vehicles[vehicle].sensor(sensor_type, name)
        if settings is None:
            raise MethodError(f"No {label} with name {name} exist on vehicle")
        err = self._sensor_errors.get((vehicle, settings.name))
        if err is not None:
            raise MethodError(err)
        return self.sim.sensors(vehicle)[settings.name]

    def getLidarData(self, lidar_name: Any, vehicle_name: Any) -> structs.LidarData:  # noqa: N802
        """Last scan: points (sensor frame, m; misses at 0), labels, sensor pose on the body, stamp (ns)."""
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            sensor = self._sensor(vehicle, SensorType.LIDAR, lidar_name, "lidar")
            data = sensor.data
            if data is None:
                return structs.LidarData()
            a = data.to_airsim(0)
            cloud = a.point_cloud if len(a.point_cloud) else np.zeros(1, np.float32)
            w, x, y, z = (float(c) for c in a.orientation_wxyz)
            return structs.LidarData(
                time_stamp=self.stamp_ns(data.time_s),
                point_cloud=cloud,
                groundtruth=a.groundtruth,
                pose=structs.Pose(vec3(*a.position), structs.Quaternionr(w, x, y, z)),
            )

    def getGpsData(self, gps_name: Any, vehicle_name: Any) -> structs.GpsData:  # noqa: N802
        """Last GNSS fix: lat, lon (deg), alt (m), eph, epv (m), NED velocity (m/s), UTC (us), validity."""
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            sensor = self._sensor(vehicle, SensorType.GPS, gps_name, "gps")
            d = sensor.data
            if d is None:
                return structs.GpsData(time_stamp=self.stamp_ns(), is_valid=False)
            lat, lon, alt = (
                float(np.asarray(a).reshape(-1)[0]) for a in (d.latitude_deg, d.longitude_deg, d.altitude_m)
            )
            vel = np.asarray(d.velocity_n, float).reshape(-1, 3)[0]
            report = structs.GnssReport(
                geo_point=structs.GeoPoint(
                    0.0 if math.isnan(lat) else lat,
                    0.0 if math.isnan(lon) else lon,
                    0.0 if math.isnan(alt) else alt,
                ),
                eph=d.eph_m,
                epv=d.epv_m,
                velocity=vec3(*np.nan_to_num(vel)),
                fix_type=int(d.fix_type),
                time_utc=(self._epoch_ns + self._time_base_ns) // 1000 + int(d.time_utc_us),
            )
            return structs.GpsData(time_stamp=self.stamp_ns(d.time_s), gnss=report, is_valid=bool(d.is_valid))

    def getImuData(self, imu_name: Any, vehicle_name: Any) -> structs.ImuData:  # noqa: N802
        """Last IMU output: NED orientation, body angular velocity (rad/s) and specific force (m/s^2)."""
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            sensor = self._sensor(vehicle, SensorType.IMU, imu_name, "IMU")
            d = sensor.data
            if d is None:
                return structs.ImuData(time_stamp=self.stamp_ns())
            w, x, y, z = (float(c) for c in np.asarray(d.orientation_wxyz).reshape(-1, 4)[0])
            return structs.ImuData(
                time_stamp=self.stamp_ns(d.time_s),
                orientation=structs.Quaternionr(w, x, y, z),
                angular_velocity=vec3(*np.asarray(d.angular_velocity_b).reshape(-1, 3)[0]),
                linear_acceleration=vec3(*np.asarray(d.linear_acceleration_b).reshape(-1, 3)[0]),
            )

    def getBarometerData(self, barometer_name: Any, vehicle_name: Any) -> None:  # noqa: N802
        """Raise MethodError: asvsim models no barometer (the answer of a vehicle without one)."""
        with self.lock:
            self._vehicle(vehicle_name)
        raise MethodError(
            f"No barometer with name {wire_arg('str', barometer_name, 'barometer_name')} exist on "
            "vehicle (asvsim models no barometer)"
        )

    def getMagnetometerData(self, magnetometer_name: Any, vehicle_name: Any) -> None:  # noqa: N802
        """Raise MethodError: asvsim models no magnetometer (the answer of a vehicle without one)."""
        with self.lock:
            self._vehicle(vehicle_name)
        raise MethodError(
            f"No magnetometer with name {wire_arg('str', magnetometer_name, 'magnetometer_name')} "
            "exist on vehicle (asvsim models no magnetometer)"
        )

    def getDistanceSensorData(self, distance_sensor_name: Any, vehicle_name: Any) -> None:  # noqa: N802
        """Raise MethodError: asvsim models no distance sensor (the answer of a vehicle without one)."""
        with self.lock:
            self._vehicle(vehicle_name)
        raise MethodError(
            f"No distance sensor with name {wire_arg('str', distance_sensor_name, 'name')} exist on "
            "vehicle (asvsim models no distance sensor)"
        )
