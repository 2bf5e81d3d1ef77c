"""Encounter cases placed in a chart world (issue 16 §4: the encounter suites accept a chart scenario)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from chartcells import LAT0, LON0, harbour_cell_fixture  # noqa: F401 (pytest fixture)

from asvsim.encounters import get_case
from asvsim.encounters.geometry import ship_cpa
from asvsim.encounters.harness import run_case
from asvsim.encounters.world import case_scene, place_case


@pytest.fixture
def chart_toml(harbour_cell, tmp_path):
    (tmp_path / harbour_cell.name).write_bytes(harbour_cell.read_bytes())
    sc = tmp_path / "harbour.toml"
    sc.write_text(f'world = {{ chart = ["{harbour_cell.name}"], origin = [{LAT0}, {LON0}], cache = false }}\n'
                  '[[vessels]]\ntype = "milliampere"\n')  # fmt: skip
    return str(sc)


def test_placing_keeps_the_encounter_geometry(chart_toml):
    case = get_case("random:1", "milliampere")
    placed = place_case(case, chart_toml, (0.0, 100.0), rotate_deg=30.0)
    assert placed.world.kind == "scenario" and placed.world.scenario == chart_toml
    # a rigid motion: CPA and TCPA of every target unchanged, headings turned by 30 deg
    for i in range(len(case.targets)):
        np.testing.assert_allclose(ship_cpa(placed, i), ship_cpa(case, i), rtol=1e-9, atol=1e-6)
    turned = math.remainder(placed.own.psi - case.own.psi - math.radians(30.0), 2 * math.pi)
    assert abs(turned) < 1e-12
    d0 = np.hypot(*(np.subtract(case.goal_n, case.own.position_n)))
    d1 = np.hypot(*(np.subtract(placed.goal_n, placed.own.position_n)))
    assert d1 == pytest.approx(d0, rel=1e-12)
    # the world is the chart's (its quay by name)
    assert any(o.name == "Main quay" for o in case_scene(placed).objects)


def test_a_point_on_land_is_refused_naming_the_ship(chart_toml):
    case = get_case("random:1", "milliampere")
    with pytest.raises(ValueError, match=r"--at: \w+ at \(.*\) m is not in the free water"):
        place_case(case, chart_toml, (0.0, -250.0))  # the west shore
    with pytest.raises(ValueError, match="finite"):
        place_case(case, chart_toml, (0.0, math.nan))


def test_a_placed_case_sails_in_the_chart_world(chart_toml):
    placed = place_case(get_case("random:1", "milliampere"), chart_toml, (0.0, 100.0))
    res = run_case(placed, "dwa", seed=0, own_vessel="milliampere")
    assert res.duration_s > 0 and res.path_length_m > 0
    own = [(x, y) for _t, ship, x, y, _psi in res.trajectory if ship == "own"]
    assert own[0] == pytest.approx((placed.own.x_n, placed.own.y_n), abs=1e-6)
    assert not res.collision


def test_cli_runs_a_case_in_a_chart_world(chart_toml, capsys, tmp_path):
    import json

    import imageio.v3 as iio

    from asvsim.cli.main import main

    plot = tmp_path / "run.png"
    assert main(["encounters", "run", "random:1", "--vessel", "milliampere", "--world", chart_toml,
                 "--at", "0,-40,0", "--json", "--plot", str(plot)]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert out["case"] == "random:1" and out["static_contact"] is None and not out["collision"]
    # the plot draws the chart's quay (grey 0.6) beside the tracks
    img = iio.imread(plot)[..., :3].astype(int)
    assert (np.abs(img - 153).max(axis=-1) <= 2).sum() > 500
    for at, msg in (("0,-250", "not in the free water"), ("0", "X,Y or X,Y,DEG"), (None, "required with --world")):
        args = ["encounters", "run", "random:1", "--vessel", "milliampere", "--world", chart_toml]
        assert main(args + (["--at", at] if at else [])) == 2
        assert msg in capsys.readouterr().err
