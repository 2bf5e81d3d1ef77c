"""Sea trials: reference transients, helm-order sign convention, zig-zag bookkeeping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.trials import free_run, helm_commands, speed_trial, turning_circle, zigzag
from asvsim.vessels import get_vessel


@pytest.mark.parametrize(("name", "t63", "t95"), [("milliampere", 6.5, 13.0), ("qiuxin", 2.6, 5.5),
                                                  ("cybership2", 6.2, 12.2)])
def test_speed_trial_transients_match_reference(name: str, t63: float, t95: float) -> None:
    result, track = speed_trial(name)
    assert result["t63_s"] == pytest.approx(t63, abs=0.1)
    assert result["t95_s"] == pytest.approx(t95, abs=0.1)
    # the reported times are where the recorded speed crosses 63 % / 95 % of the steady speed
    u63 = np.interp(result["t63_s"], track.t, track.speed)
    assert u63 == pytest.approx(0.63 * result["steady_speed_mps"], rel=1e-3)


@pytest.mark.parametrize("name", ["milliampere", "qiuxin", "cybership2", "mariner"])
def test_positive_helm_turns_to_starboard_in_paper_mode(name: str) -> None:
    p = get_vessel(name)
    helm = 20.0 if p.model != "mariner" else 35.0
    stbd, _ = turning_circle(name, helm, duration_s=300 if p.model != "mariner" else 700)
    port, _ = turning_circle(name, -helm, duration_s=300 if p.model != "mariner" else 700)
    assert stbd["final_yaw_rate_dps"] > 0 > port["final_yaw_rate_dps"]


def test_helm_limits_are_checked() -> None:
    with pytest.raises(ValueError, match=r"rudder must be within \+-30 deg for CyberShip II"):
        helm_commands(get_vessel("cybership2"), 45.0)
    with pytest.raises(ValueError, match=r"rudder must be within \+-40 deg for Mariner"):
        turning_circle("mariner", 50.0)


def test_zigzag_overshoots_are_consistent_with_the_track() -> None:
    result, track = zigzag("mariner", 10.0)
    psi = np.degrees(np.unwrap(track.eta[:, 2]))
    first_port_crossing = int(np.argmax(psi <= -10.0))
    assert psi[:first_port_crossing].max() == pytest.approx(10.0 + result["first_overshoot_deg"], abs=1e-9)
    assert result["first_overshoot_deg"] > 0 and result["second_overshoot_deg"] > 0
    assert 50 < result["period_s"] < 1000


def test_free_run_reference_state() -> None:
    """MilliAmpere thrusts (1, 1), angles (0.55, 0.5): a 5.6 m radius port turn (reference §8.2)."""
    result, _ = free_run("milliampere", [1, 1], [0.55, 0.5], 300.0)
    assert result["u_mps"] == pytest.approx(1.130, abs=2e-3)
    assert result["r_dps"] == pytest.approx(math.degrees(-0.2886), abs=0.05)
    radius = math.hypot(result["u_mps"], result["v_mps"]) / abs(math.radians(result["r_dps"]))
    assert radius == pytest.approx(5.6, abs=0.1)
