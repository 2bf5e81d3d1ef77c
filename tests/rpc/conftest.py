"""Fixtures: a real `VesselService` behind a real `RpcServer` on 127.0.0.1 (ephemeral port)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from asvsim.rpc.server import RpcServer
from asvsim.rpc.service import ServeConfig, VesselService
from asvsim.rpc.settings import parse_settings

# Open water 2 km square, 20 m deep, no traffic: nothing to hit unless a test puts it there.
OPEN_WATER = """
name = "open_water"
seed = 0
[world]
name = "open_water"
water = { box = [0.0, 0.0, 2000.0, 2000.0, 0.0] }
depth_m = 20.0
[[vessels]]
name = "V"
type = "milliampere"
pose = [0.0, 0.0, 0.0]
"""

# The RL documentation's settings (reference §4.2) plus GNSS, IMU and a dataset camera size.
RL_SETTINGS = {
    "SettingsVersion": 2.0,
    "SimMode": "Vessel",
    "ClockSpeed": 1,
    "CameraDefaults": {"CaptureSettings": [{"ImageType": 0, "Width": 64, "Height": 48, "FOV_Degrees": 90}]},
    "Vehicles": {
        "Drone1": {
            "VehicleType": "MilliAmpere",
            "HydroDynamics": {"hydrodynamics_engine": "FossenCurrent"},
            "PawnPath": "DefaultVessel",
            "Sensors": {
                "lidar1": {
                    "SensorType": 6,
                    "Enabled": True,
                    "NumberOfChannels": 1,
                    "RotationsPerSecond": 1,
                    "MeasurementsPerCycle": 450,
                    "Range": 100,
                    "Z": -3.2,
                    "VerticalFOVUpper": -2,
                    "VerticalFOVLower": -3,
                    "HorizontalFOVStart": -180,
                    "HorizontalFOVEnd": 180,
                },
                "Gps": {"SensorType": 3, "Enabled": True},
                "Imu": {"SensorType": 2, "Enabled": True},
            },
        }
    },
}


@pytest.fixture(scope="session")
def open_water(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("scenario") / "open_water.toml"
    path.write_text(OPEN_WATER)
    return path


class Served:
    """A running service + server; `address` for clients."""

    def __init__(self, config: ServeConfig) -> None:
        self.service = VesselService(config)
        self.server = RpcServer("127.0.0.1", 0)
        self.service.bind(self.server)
        self.address = self.server.start()
        self.service.start()

    def close(self) -> None:
        self.server.stop()
        self.service.stop()


@pytest.fixture
def served_factory(open_water):
    made = []

    def make(settings: dict | None = None, scenario: str | Path | None = None, **kwargs) -> Served:
        cfg = ServeConfig(
            settings=parse_settings(json.dumps(settings or RL_SETTINGS)),
            scenario=scenario or open_water,
            **({"clock": "lockstep"} | kwargs),
        )
        s = Served(cfg)
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()


@pytest.fixture
def served(served_factory) -> Served:
    """Lockstep server in open water with the RL settings (vehicle "Drone1")."""
    return served_factory()
