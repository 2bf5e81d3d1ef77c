"""`asvsim run` and `asvsim scenario validate` end to end (real files)."""

from __future__ import annotations

import csv
import json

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
