"""Physical limits (issue 13 §2, §3): absurd disturbances, steps and durations are named errors;
a state that becomes non-finite is an error where it happens."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from asvsim.dynamics import Disturbances
from asvsim.dynamics.limits import SimulationDiverged, check_finite_state, check_physics_dt, check_range
from asvsim.trials import free_run


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"current_speed": 1e9}, r"current_speed must be in \[0, 10\] m/s"),
        ({"wind_speed": 1e9}, r"wind_speed must be in \[0, 100\] m/s"),
        ({"wind_speed": np.array([5.0, 500.0])}, r"wind_speed must be in \[0, 100\] m/s"),
        ({"wind_force": -1e300}, r"wind_force must be in \[-1e\+08, 1e\+08\] N"),
        ({"depth": 1e300}, r"depth must be in \(0, 1e\+06\] m"),
        ({"current_dir": math.nan}, "current_dir must be finite"),
    ],
)
def test_absurd_disturbances_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Disturbances(**kwargs)


def test_physical_extremes_are_accepted():
    env = Disturbances(current_speed=8.0, wind_speed=70.0, wind_force=5e6, depth=math.inf)
    assert env.wind_speed == 70.0
    assert Disturbances(depth=10_000.0).depth == 10_000.0


def test_range_checks():
    assert check_physics_dt(0.01) == 0.01
    for bad in (0.0, 1e-9, 0.6, math.nan, "0.1", True):
        with pytest.raises(ValueError, match=r"physics_dt must be in \[0.0001, 0.5\] s"):
            check_physics_dt(bad)
    with pytest.raises(ValueError, match=r"duration must be in \(0, 10\] s, got 0"):
        check_range("duration", 0, 0.0, 10.0, "s", lo_open=True)


def test_non_finite_state_is_an_error_naming_the_time():
    x = np.zeros((3, 6))
    check_finite_state(x, 1.0)
    x[1, 4] = np.inf
    with pytest.raises(SimulationDiverged, match=r"\[1\] became non-finite at t = 2.500 s"):
        check_finite_state(x, 2.5)


def test_long_trials_keep_their_track_bounded():
    result, track = free_run("milliampere", [1, 1], [0.5, 0.5], 20_000.0, dt=0.5)
    assert len(track.t) <= 100_001 and track.t[-1] == pytest.approx(20_000.0)
    assert math.isfinite(result["x_m"])
    with pytest.raises(ValueError, match="steps exceeds 1e\\+08"):
        free_run("milliampere", [1, 1], [0.5, 0.5], 1e6, dt=1e-4)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--wind", "1e9", "0"], "wind_speed must be in [0, 100] m/s"),
        (["--current", "1e9", "0"], "current_speed must be in [0, 10] m/s"),
        (["--dt", "1e-9"], "dt must be in [0.0001, 1] s"),
    ],
)
def test_trial_cli_refuses_absurd_inputs_with_json_free_output(args, message):
    cmd = [sys.executable, "-m", "asvsim.cli.main", "trial", "run", "--vessel", "milliampere", "--thrusts", "1,1",
           "--angles", "0.5,0.5", "--duration", "10", "--json", *args]  # fmt: skip
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and message in res.stderr and res.stdout == ""
