"""Bad input: an error that names the field and the allowed values; the state is unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.dynamics import Disturbances, VesselDynamics
from asvsim.vessels import get_vessel


@pytest.fixture
def dyn() -> VesselDynamics:
    return VesselDynamics(get_vessel("milliampere"))


@pytest.mark.parametrize(("thrust", "angle", "match"), [
    ([[math.nan, 1.0]], [[0.5, 0.5]], "thrust must be finite"),
    ([[1.0, 1.0]], [[math.inf, 0.5]], "angle must be finite"),
    ([[1.5, 1.0]], [[0.5, 0.5]], r"thrust\[0\].*\[0, 1\]"),
    ([[-0.5, 1.0]], [[0.5, 0.5]], r"thrust\[0\].*\[0, 1\]"),
    ([[1.0, 1.0]], [[0.5, 1.2]], r"angle\[1\].*\[0, 1\]"),
    ([[1.0]], [[0.5, 0.5]], "thrust must have 2 value"),
])
def test_bad_commands_are_rejected_and_state_kept(dyn, thrust, angle, match) -> None:
    x = dyn.initial_state(1, nu_b=[1.0, 0.0, 0.0])
    before = x.copy()
    with pytest.raises(ValueError, match=match):
        dyn.step(x, thrust, angle, dt=0.1)
    assert np.array_equal(x, before)


def test_reverse_thrust_only_where_allowed() -> None:
    q = VesselDynamics(get_vessel("qiuxin"))
    q.validate_controls([[-1.0, -0.5]], [[0.5, 0.5]])
    with pytest.raises(ValueError, match=r"\[0, 1\].*asvsim mode"):
        VesselDynamics(get_vessel("qiuxin"), mode="asvsim").validate_controls([[-1.0, 0.0]], [[0.5, 0.5]])


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"current_speed": -1.0}, r"current_speed must be in \[0, 10\] m/s"),
    ({"wind_dir": math.nan}, "wind_dir must be finite"),
    ({"depth": 0.0}, r"depth must be in \(0, "),
])
def test_bad_disturbances(kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        Disturbances(**kwargs)


def test_bad_mode_integrator_dt(dyn) -> None:
    with pytest.raises(ValueError, match="mode must be one of paper, asvsim"):
        VesselDynamics(get_vessel("milliampere"), mode="fast")
    with pytest.raises(ValueError, match="integrator must be one of euler, rk4"):
        VesselDynamics(get_vessel("milliampere"), integrator="rk45")
    with pytest.raises(ValueError, match="dt must be > 0"):
        dyn.step(dyn.initial_state(1), [[0, 0]], [[0.5, 0.5]], dt=-1.0)
