"""Sensor construction from AirSim settings blocks and scenario tables."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.sensors import Gnss, Imu, Lidar, Radar
from asvsim.sensors.factory import sensor_from_airsim, sensor_from_table
from asvsim.sensors.gnss.config import GeoOrigin


def test_airsim_blocks_by_sensor_type():
    lidar = sensor_from_airsim("lidar1", {"SensorType": 6, "NumberOfChannels": 1, "MeasurementsPerCycle": 450,
                                          "RotationsPerSecond": 1, "Z": -3.2})  # fmt: skip
    assert isinstance(lidar, Lidar) and lidar.cfg.n_rays == 450 and lidar.update_period_s == 1.0
    origin = GeoOrigin(latitude_deg=51.0, longitude_deg=4.0, altitude_m=0.0)
    gps = sensor_from_airsim("gps", {"SensorType": 3, "UpdateFrequency": 10}, origin=origin)
    assert isinstance(gps, Gnss) and gps.cfg.origin == origin and gps.update_period_s == pytest.approx(0.1)
    imu = sensor_from_airsim("imu", {"SensorType": 2, "GenerateNoise": True}, rng=np.random.default_rng(0))
    assert isinstance(imu, Imu) and imu.cfg.generate_noise
    with pytest.raises(ValueError, match="SensorType"):
        sensor_from_airsim("baro", {"SensorType": 1})


def test_scenario_tables():
    radar = sensor_from_table({"type": "radar", "name": "r", "range_m": 1500.0, "horizontal_beamwidth_deg": 1.2,
                               "Z": -8.0, "clutter": {"wind_speed_mps": 3.0, "wind_from_deg": 90.0}},
                              rng=np.random.default_rng(0))  # fmt: skip
    assert isinstance(radar, Radar) and radar.name == "r" and radar.cfg.range_m == 1500.0
    assert radar.cfg.horizontal_beamwidth_rad == pytest.approx(math.radians(1.2))
    assert radar.cfg.mount.p_bs_b == (0.0, 0.0, -8.0) and radar.cfg.clutter.wind_from_rad == pytest.approx(math.pi / 2)
    lidar = sensor_from_table({"type": "lidar", "NumberOfChannels": 8, "VerticalFOVUpper": -2})
    assert lidar.name == "lidar" and lidar.cfg.channels == 8
    assert lidar.cfg.vertical_fov_upper_rad == pytest.approx(math.radians(-2))


def test_scenario_table_errors_name_the_key():
    with pytest.raises(ValueError, match="type must be one of"):
        sensor_from_table({"type": "sonar"})
    with pytest.raises(ValueError, match="NumberOfChanels"):
        sensor_from_table({"type": "lidar", "NumberOfChanels": 8})
    with pytest.raises(ValueError, match="range_km"):
        sensor_from_table({"type": "radar", "range_km": 5}, rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match="wind"):
        sensor_from_table({"type": "radar", "clutter": {"wind": 3}}, rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match="image_size_px"):
        sensor_from_table({"type": "radar", "image_size_px": 0}, rng=np.random.default_rng(0))


def test_a_vessels_tables_become_its_sensors_checked_before_any_is_made():
    from asvsim.sensors.factory import sensors_from_tables

    tables = [{"type": "lidar", "NumberOfChannels": 2}, {"type": "gnss", "name": "gps"}, {"type": "imu"}]
    sensors = sensors_from_tables(tables, rng=np.random.default_rng(1))
    assert [type(s) for s in sensors] == [Lidar, Gnss, Imu] and [s.name for s in sensors] == ["lidar", "gps", "imu"]
    with pytest.raises(ValueError, match="unique"):
        sensors_from_tables([{"type": "imu"}, {"type": "imu"}], rng=np.random.default_rng(1))
    with pytest.raises(ValueError, match=r"sensors\[1\].lidar.NumberOfChannels must be an integer in \[1, 1024\]"):
        bad = [{"type": "imu"}, {"type": "lidar", "NumberOfChannels": 4096}]
        sensors_from_tables(bad, rng=np.random.default_rng(1))


def test_the_sensor_tables_of_a_scenario_file_become_sensors(tmp_path):
    from asvsim.sensors.factory import sensors_from_tables
    from asvsim.sim import load_scenario

    path = tmp_path / "s.toml"
    path.write_text(
        """
name = "s"
[world]
water = { box = [0.0, 0.0, 500.0, 500.0, 0.0] }
depth_m = 10.0
[[vessels]]
name = "V"
type = "milliampere"
pose = [0.0, 0.0, 0.0]
[[vessels.sensors]]
type = "lidar"
name = "top"
NumberOfChannels = 4
Z = -3.0
[[vessels.sensors]]
type = "radar"
range_m = 1500.0
"""
    )
    (spec,) = load_scenario(path).vessels
    lidar, radar = sensors_from_tables(spec.sensors, rng=np.random.default_rng(0))
    assert isinstance(lidar, Lidar) and lidar.name == "top" and lidar.cfg.channels == 4
    assert lidar.cfg.mount.p_bs_b == (0.0, 0.0, -3.0)
    assert isinstance(radar, Radar) and radar.cfg.range_m == 1500.0
