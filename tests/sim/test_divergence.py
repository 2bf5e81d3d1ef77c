"""A state that becomes non-finite is an error where it happens (issue 13 §2): the Simulator names
the vessel and the time, and a server whose simulation failed says so to every client."""

from __future__ import annotations

import math

import pytest

from asvsim.dynamics.limits import SimulationDiverged
from asvsim.sim import Simulator


def test_simulator_names_the_vessel_and_the_time():
    sim = Simulator.from_scenario("lake")
    sim.set_disturbances(wind_force_n=1e8, wind_force_dir_rad=0.0)  # allowed, but far beyond a 5 m boat
    with pytest.raises(SimulationDiverged, match=r"vessel 'Vessel1' \(world 0\) became non-finite by t = "):
        sim.step(1000)
    assert sim.time_s < 1.0  # it stopped where it happened, not after the run
    with pytest.raises(SimulationDiverged):
        sim.step(1)  # and keeps saying so


def test_normal_runs_never_trip_the_check():
    sim = Simulator.from_scenario("port")
    sim.set_disturbances(wind_speed_mps=30.0, wind_dir_rad=1.0, current_speed_mps=2.0, current_dir_rad=0.5)
    for name in sim.vessel_names:
        sim.set_controls(name, 1.0, 0.7)
    sim.step(3000)
    assert all(math.isfinite(v) for v in sim.vessel_state(sim.vessel_names[0]).eta_n)
