"""The example scripts (Listing 1 PID, hello_vessel, PCG port demo) run end to end against a server."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run_example(name: str, port: int, *args: str) -> str:
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / name), "--port", str(port), "--lockstep", *args],
        capture_output=True,
        text=True,
        timeout=240,
    )
    assert out.returncode == 0, out.stderr
    return out.stdout


DEFAULT_LIKE = {
    "SimMode": "Vessel",
    "Vehicles": {
        "MilliAmpere": {
            "VehicleType": "MilliAmpere",
            "HydroDynamics": {"hydrodynamics_engine": ""},
            "Sensors": {
                "Gps": {"SensorType": 3, "Enabled": True},
                "Lidar1": {"SensorType": 6, "Enabled": True, "NumberOfChannels": 1, "MeasurementsPerCycle": 90},
            },
        }
    },
}


def test_listing1_pid_holds_one_knot(served_factory):
    s = served_factory(DEFAULT_LIKE)
    out = run_example("rpc_listing1_pid.py", s.address[1], "--seconds", "60")
    final = float(re.search(r"last 20 s ([0-9.]+) m/s", out).group(1))
    assert final == pytest.approx(0.51, abs=0.03)
    assert s.service.sim.time_s == pytest.approx(60.0)


def test_hello_vessel_flow(served_factory):
    s = served_factory(DEFAULT_LIKE)
    out = run_example("rpc_hello_vessel.py", s.address[1])
    assert "Connected!" in out and "API control enabled: True" in out
    heading = float(re.search(r"heading (-?[0-9.]+) deg", out).group(1))
    assert heading > 20.0  # it turned to starboard
    assert "after reset: <Vector3r x_val=0.0, y_val=0.0, z_val=0.0>" in out


def test_pcg_port_demo_flow(served_factory):
    s = served_factory(DEFAULT_LIKE, scenario="port")
    out = run_example("rpc_pcg_port_demo.py", s.address[1], "--seed", "3", "--seconds", "120")
    assert "generation active: True" in out and "terrain: True" in out
    assert "reached goal 1" in out
    names = [o.name for o in s.service.sim.traffic]
    assert {"NPCSpawn_0", "BuoySpawn_0"} <= set(names)
