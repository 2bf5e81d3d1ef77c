"""`asvsim run` and `asvsim scenario validate` end to end (real files)."""

from __future__ import annotations

import csv
import json

import pytest

from asvsim.cli.main import main


def test_run_writes_trajectory(tmp_path, capsys):
    out = tmp_path / "traj.csv"
    rc = main(["run", "lake", "--duration", "5", "--thrust", "1.0", "--sample", "1", "--out", str(out), "--json"])
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["time_s"] == 5.0 and summary["steps"] == 500
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 6 and rows[0]["vessel"] == "Vessel1"
    xs = [float(r["x_n_m"]) for r in rows]
    assert xs == sorted(xs) and xs[-1] > xs[0]  # full ahead, heading north


def test_scenario_validate_ok_and_errors(tmp_path, capsys):
    assert main(["scenario", "validate", "canal", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["name"] == "canal"
    bad = tmp_path / "bad.toml"
    bad.write_text('[world]\nwater = { box = [0, 0, 10, 10, 0] }\n[[vessels]]\ntype = "milliampere"\nspeed = 3\n')
    assert main(["scenario", "validate", str(bad)]) == 2
    assert "vessels[0]" in capsys.readouterr().err


SETTINGS = {
    "SettingsVersion": 2.0,
    "SimMode": "Vessel",
    "Vehicles": {
        "Boat1": {"VehicleType": "MilliAmpere", "X": 0, "Y": 0, "Sensors": {"Gps": {"SensorType": 3, "Enabled": True}}},
        "Boat2": {"VehicleType": "MilliAmpere", "X": 20, "Y": 15},
    },
}


def test_airsim_settings_validate_and_run(tmp_path, capsys):
    path = tmp_path / "settings.json"
    path.write_text(json.dumps(SETTINGS))
    assert main(["scenario", "validate", str(path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert [(v["name"], v["type"], v["sensors"]) for v in summary["vessels"]] == [
        ("Boat1", "milliampere", ["Gps"]),
        ("Boat2", "milliampere", []),
    ]
    assert main(["run", "lake", "--settings", str(path), "--duration", "10", "--thrust", "0.8", "--json"]) == 0
    run = json.loads(capsys.readouterr().out)
    b1, b2 = run["vessels"]["Boat1"]["eta_n"], run["vessels"]["Boat2"]["eta_n"]
    # Same vessel, same commands, straight ahead in calm water: the settings' offset (NED m) is kept.
    assert b2[0] - b1[0] == pytest.approx(20.0, abs=1e-6) and b2[1] - b1[1] == pytest.approx(15.0, abs=1e-6)
    assert b1[0] > 1.0  # it moved


def test_airsim_settings_bad_sim_mode(tmp_path, capsys):
    path = tmp_path / "settings.json"
    path.write_text(json.dumps({**SETTINGS, "SimMode": "Multirotor"}))
    assert main(["scenario", "validate", str(path)]) == 2
    assert "SimMode" in capsys.readouterr().err
