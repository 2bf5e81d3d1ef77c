"""Mariner (MSS mariner.m) turning circles against reference §8.1 and the shallow-water trend."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.dynamics import shallow_water_factor
from asvsim.trials import turning_circle
from asvsim.trials.common import make_dynamics, run


@pytest.mark.parametrize(("helm", "radius", "diameter"), [(-35.0, 576.0, 1027.0), (35.0, 556.0, 1059.0),
                                                          (-20.0, 645.0, 1174.0)])
def test_mss_exturncircle_paper_mode(helm: float, radius: float, diameter: float) -> None:
    result, _ = turning_circle("mariner", helm, mode="paper")
    assert result["steady_radius_m"] == pytest.approx(radius, rel=0.01)
    assert result["tactical_diameter_m"] == pytest.approx(diameter, rel=0.01)
    assert math.copysign(1.0, result["final_yaw_rate_dps"]) == math.copysign(1.0, helm)


@pytest.mark.parametrize(("angle", "radius", "diameter"), [(1.0, 590.0, 1062.0), (0.0, 567.0, 1088.0)])
def test_asvsim_mode_instant_rudder(angle: float, radius: float, diameter: float) -> None:
    """Reference §8.1 'ASVSim mapping' rows: delta = a - 0.5 rad applied instantly, Euler at 3 ms."""
    dyn = make_dynamics("mariner", "asvsim", integrator="euler")
    cmds = {False: ([1.0], [0.5]), True: ([1.0], [angle])}
    _, tr = run(dyn, dyn.initial_state(1), 700.0, 0.003, lambda t, x: cmds[round(t) >= 100], record_every_s=0.3)
    radius_sim = tr.speed[-1] / abs(tr.nu[-1, 2])
    dpsi = np.abs(np.unwrap(tr.eta[:, 2]))
    i180 = int(np.argmax(dpsi >= math.pi))
    assert radius_sim == pytest.approx(radius, rel=0.01)
    assert abs(tr.eta[i180, 1]) == pytest.approx(diameter, rel=0.01)


def test_zero_rudder_drifts_to_starboard() -> None:
    """With zero rudder Mariner turns slowly to starboard (Y0/N0), r -> +0.170 deg/s (reference §7)."""
    dyn = make_dynamics("mariner", "paper")
    x = dyn.step(dyn.initial_state(1), [[1.0]], [[0.5]], dt=0.1, nsteps=20000)
    assert math.degrees(x[0, 5]) == pytest.approx(0.170, abs=0.005)


def test_shallow_water_grows_the_tactical_diameter() -> None:
    T = 8.23
    deep, _ = turning_circle("mariner", 35.0)
    very_deep, _ = turning_circle("mariner", 35.0, depth_m=1e6)
    assert very_deep["tactical_diameter_m"] == pytest.approx(deep["tactical_diameter_m"], rel=1e-5)
    diameters = [turning_circle("mariner", 35.0, depth_m=T * ratio)[0]["tactical_diameter_m"]
                 for ratio in (10.0, 3.0, 2.0, 1.5, 1.25)]
    assert deep["tactical_diameter_m"] < diameters[0]
    assert all(a < b for a, b in zip(diameters, diameters[1:], strict=False)), diameters


def test_shallow_water_validity_limit() -> None:
    assert shallow_water_factor(8.23, 1e9, 0.6, 23.17) == pytest.approx(1.0, abs=1e-7)
    with pytest.raises(ValueError, match="T/h"):
        shallow_water_factor(8.23, 9.0, 0.6, 23.17)
    with pytest.raises(ValueError, match="T/h"):
        turning_circle("mariner", 35.0, depth_m=10.0)
    dyn = make_dynamics("mariner", "paper")
    from asvsim.dynamics import Disturbances

    with pytest.warns(RuntimeWarning, match="outside the shallow-water"):
        dyn.step(dyn.initial_state(1), [[1.0]], [[0.5]], Disturbances(depth=9.0), dt=0.1)


def test_mariner_propulsion_commands_speed() -> None:
    dyn = make_dynamics("mariner", "paper")
    speeds = []
    for s in (1.0, 0.75, 0.5):
        x = dyn.step(dyn.initial_state(1), [[s]], [[0.5]], dt=0.1, nsteps=30000)
        speeds.append(float(np.hypot(dyn.speed_through_water(x)[0], x[0, 4])))
    assert speeds[0] == pytest.approx(7.63, abs=0.05)  # U at zero rudder (reference §7)
    assert speeds[0] > speeds[1] > speeds[2] > 0.3 * speeds[0]
    asv = make_dynamics("mariner", "asvsim")
    x = asv.step(asv.initial_state(1), [[0.5]], [[0.5]], dt=0.1, nsteps=3000)
    y = asv.step(asv.initial_state(1), [[1.0]], [[0.5]], dt=0.1, nsteps=3000)
    assert np.array_equal(x[:, :6], y[:, :6])  # the original ignores thrust
