"""The vessel registry: built-in data, cited sources, TOML-only additions, clear errors."""

from __future__ import annotations

import pytest

from asvsim.dynamics import VesselDynamics
from asvsim.vessels import get_vessel, list_vessels, load_vessel_toml

GOOD = """
name = "testboat"
display_name = "Test boat"
model = "fossen"
length_m = 4.0
beam_m = 1.5
draft_m = 0.3
block_coefficient = 0.5
design_speed_mps = 2.0
mass_matrix = [[500.0, 0, 0], [0, 600.0, 0], [0, 0, 800.0]]
[damping]
X_u = -50.0
X_uu = -20.0
X_uuu = 0.0
Y_v = -100.0
Y_vv = 0.0
Y_rv = 0.0
Y_vvv = 0.0
Y_r = 0.0
Y_vr = 0.0
Y_rr = 0.0
N_v = 0.0
N_vv = 0.0
N_rv = 0.0
N_r = -200.0
N_vr = 0.0
N_rr = 0.0
N_rrr = 0.0
[wind]
frontal_area_m2 = 1.0
lateral_area_m2 = 2.0
[[thrusters]]
x_m = -2.0
y_m = 0.0
max_thrust_n = 150.0
"""


def test_builtin_vessels_are_listed_with_sources() -> None:
    assert set(list_vessels()) >= {"milliampere", "qiuxin", "cybership2", "mariner"}
    for name in list_vessels():
        assert get_vessel(name).sources, name
    assert get_vessel("CyberShip II").name == "cybership2"
    assert get_vessel("MilliAmpere") is get_vessel("milliampere")


def test_a_new_vessel_takes_a_toml_file(tmp_path) -> None:
    path = tmp_path / "testboat.toml"
    path.write_text(GOOD)
    params = load_vessel_toml(path)
    dyn = VesselDynamics(params)
    x = dyn.step(dyn.initial_state(1), [[1.0]], [[0.5]], dt=0.05, nsteps=4000)
    # linear + quadratic surge damping: 50 u + 20 u^2 = 150 -> u = (-50 + sqrt(50^2 + 4*20*150)) / 40
    assert x[0, 3] == pytest.approx((-50 + (50**2 + 4 * 20 * 150) ** 0.5) / 40, abs=1e-6)


def test_unknown_vessel_names_the_known_ones() -> None:
    with pytest.raises(ValueError, match="unknown vessel 'titanic'.*milliampere"):
        get_vessel("titanic")


@pytest.mark.parametrize(("edit", "match"), [
    (lambda s: s.replace("N_r = -200.0\n", ""), r"missing field\(s\): damping.N_r"),
    (lambda s: s.replace("beam_m = 1.5\n", "").replace("draft_m = 0.3\n", ""), "beam_m, draft_m"),
    (lambda s: s.replace("max_thrust_n = 150.0", "max_thrust_n = -1.0"), "max_thrust_n must be > 0"),
    (lambda s: s.replace('model = "fossen"', 'model = "abkowitz"'), "model must be 'fossen' or 'mariner'"),
    (lambda s: s.replace("length_m = 4.0", 'length_m = "long"'), "length_m must be a number"),
    (lambda s: s + "\n[[[broken", "malformed TOML"),
    (lambda s: s.replace("x_m = -2.0", "x_m = -2.0\nspeed = 3"), r"unknown field\(s\) thrusters\[0\].speed"),
])
def test_bad_vessel_toml_names_the_field(tmp_path, edit, match) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(edit(GOOD))
    with pytest.raises(ValueError, match=match):
        load_vessel_toml(path)
