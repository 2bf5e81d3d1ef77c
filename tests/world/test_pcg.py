"""Procedural port channels: determinism, variety, geometry invariants over 1,000 seeds, errors."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point

from asvsim.cli import pcg as pcg_cli
from asvsim.world.pcg import PortParams, generate_port


def _check_port(port, tol: float = 1e-6) -> None:
    p = port.params
    water = port.scene.water_polygon()
    assert water.is_valid and len(water.interiors) == 0
    quay = port.scene.objects[0].polygon()
    assert quay.is_valid and len(quay.interiors) == 1
    assert not quay.intersects(water.buffer(-1e-3))  # the wall never reaches into the water
    # Width within range everywhere along the centre line (no inlets: water is the channel).
    lo, hi = p.width_m
    assert np.all(port.widths_m >= lo) and np.all(port.widths_m <= hi)
    line = LineString(port.centre_n)
    s = np.linspace(0.0, line.length, 200)
    pts = shapely.points(np.array([line.interpolate(d).coords[0] for d in s]))
    width = 2.0 * shapely.distance(pts, water.exterior)
    assert width.min() >= lo * (1 - 2e-3) and width.max() <= hi + 1e-3, (p.seed, width.min(), width.max())
    # Every goal in water and reachable along the centre line, gates inside or on the edge.
    for k, g in enumerate(port.goals(), start=1):
        assert water.contains(Point(g.centre_n))
        assert water.buffer(1e-6).contains(LineString(port.centre_n[: k + 1]))
        for q in (g.left_n, g.right_n):  # on the edge, up to the polygonised arcs (0.2 %)
            assert water.distance(Point(q)) < 2e-3 * hi
    last = port.goal(port.segments)
    assert shapely.distance(Point(last.left_n), water.exterior) < 1e-3


@pytest.mark.slow
def test_thousand_seeds_valid_and_distinct():
    hashes = set()
    for seed in range(1000):
        port = generate_port(PortParams(segments=8, seed=seed))
        _check_port(port)
        hashes.add(port.scene.geometry_hash())
    assert len(hashes) == 1000


def test_same_seed_same_world_bit_for_bit():
    a = generate_port(segments=20, seed=123, inlets=2)
    b = generate_port(segments=20, seed=123, inlets=2)
    assert a.scene.geometry_hash() == b.scene.geometry_hash()
    assert np.array_equal(a.centre_n, b.centre_n)
    assert a.summary() == b.summary()


@pytest.mark.parametrize("seed", [0, 7, 99])
def test_long_channels_and_custom_ranges(seed):
    port = generate_port(segments=20, seed=seed, width_m=(40.0, 60.0), length_m=(40.0, 80.0), angle_deg=(-30.0, 30.0))
    _check_port(port)
    seg = np.hypot(*np.diff(port.centre_n, axis=0).T)
    assert np.all((seg >= 40.0 - 1e-9) & (seg <= 80.0 + 1e-9))
    turns = np.degrees(np.abs(np.angle(np.exp(1j * np.diff(port.headings_rad)))))
    assert np.all(turns <= 30.0 + 1e-9)
    assert port.length_m == pytest.approx(seg.sum())


def test_inlets_open_off_the_channel():
    port = generate_port(segments=12, seed=4, inlets=3)
    assert len(port.inlets) == 3
    water = port.scene.water_polygon()
    assert water.is_valid and water.area > port.channel_polygon.area + 3 * 15.0 * 15.0 * 0.99
    for basin in port.inlets:
        assert basin.intersects(port.channel_polygon)  # opens into the channel


def test_goal_gate_is_perpendicular_on_straight_channel():
    port = generate_port(segments=3, seed=1, angle_deg=(0.0, 0.0), width_m=(30.0, 30.0))
    g = port.goal(2)
    assert np.allclose(g.centre_n[1], 0.0) and g.centre_n[0] > 0
    assert np.allclose(g.left_n, g.centre_n + [0.0, -15.0])  # port side is west when heading north
    assert np.allclose(g.right_n, g.centre_n + [0.0, 15.0])
    with pytest.raises(ValueError, match="goal k"):
        port.goal(0)
    with pytest.raises(ValueError, match="goal k"):
        port.goal(4)


def test_impossible_parameters_raise_naming_them():
    with pytest.raises(ValueError, match="angle_deg"):
        generate_port(segments=40, seed=0, angle_deg=(40.0, 45.0), max_attempts=3000)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"segments": 0}, "segments"),
        ({"length_m": (60.0, 30.0)}, "length_m"),
        ({"angle_deg": (-120.0, 0.0)}, "angle_deg"),
        ({"width_m": (0.0, 10.0)}, "width_m"),
        ({"seed": 1.5}, "seed"),
        ({"depth_m": -1.0}, "depth_m"),
        ({"inlets": -1}, "inlets"),
    ],
)
def test_bad_parameters_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        PortParams(**kwargs)


def test_cli_json_and_plot(tmp_path, capsys):
    ap = argparse.ArgumentParser()
    pcg_cli.register(ap.add_subparsers())
    png = tmp_path / "port.png"
    args = ap.parse_args(["pcg", "--seed", "5", "--segments", "6", "--width", "20", "30", "--json", "--plot", str(png)])
    assert args.func(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"hash", "goals", "min_width_m", "max_width_m", "length_m"}
    assert len(out["goals"]) == 6 and 20.0 <= out["min_width_m"] <= out["max_width_m"] <= 30.0
    assert out["hash"] == generate_port(segments=6, seed=5, width_m=(20.0, 30.0)).scene.geometry_hash()
    assert png.stat().st_size > 1000


def test_inlets_valid_over_many_seeds():
    for seed in range(100):
        port = generate_port(segments=8, seed=seed, inlets=2)
        water = port.scene.water_polygon()
        quay = port.scene.objects[0].polygon()
        assert water.is_valid and quay.is_valid and len(port.inlets) == 2
        assert not quay.intersects(water.buffer(-1e-3))
        assert water.area > port.channel_polygon.area
