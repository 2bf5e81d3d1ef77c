"""Example environments and the [world] builder: plausible sizes, classes, loading by name/path."""

from __future__ import annotations

import numpy as np
import pytest

from asvsim.world.collision import StaticCollider, grounding_contact
from asvsim.world.environments import build_world, list_scenarios, load_world, scenario_path
from asvsim.world.scene import Bathymetry, SemanticClass, hull_footprint


def test_bundled_scenarios_listed():
    assert {"lake", "port", "canal", "pcg_port"} <= set(list_scenarios())
    with pytest.raises(FileNotFoundError, match="bundled"):
        scenario_path("atlantis")


def _classes(scene):
    return {o.semantic for o in scene.objects}


def test_lake():
    s = load_world("lake")
    water = s.water_polygon()
    x0, y0, x1, y1 = water.bounds
    assert 500 <= x1 - x0 <= 700 and 300 <= y1 - y0 <= 500  # about 600 m x 400 m
    assert {SemanticClass.BUOY, SemanticClass.JETTY, SemanticClass.VEGETATION} <= _classes(s)
    assert isinstance(s.depth, Bathymetry)
    assert s.depth_at(np.array([0.0, 0.0])) == pytest.approx(6.0)
    assert s.depth_at(np.array([300.0, -40.0])) == pytest.approx(1.2)  # the island's shoal


def test_port():
    s = load_world("port")
    c = _classes(s)
    assert {SemanticClass.QUAY_WALL, SemanticClass.VESSEL, SemanticClass.CRANE, SemanticClass.BUILDING} <= c
    cranes = [o for o in s.objects if o.semantic == SemanticClass.CRANE]
    assert len(cranes) == 3 and all(o.z_top <= -40 for o in cranes)
    # Moored vessels float in the water, buildings and cranes stand on land.
    water = s.water_polygon()
    for o in s.objects:
        p = o.polygon()
        if o.semantic == SemanticClass.VESSEL:
            assert water.contains(p)
        if o.semantic in (SemanticClass.CRANE, SemanticClass.BUILDING):
            assert not water.intersects(p)
    assert s.depth_at(np.array([0.0, 0.0])) == pytest.approx(14.0)


def test_canal():
    s = load_world("canal")
    water = s.water_polygon()
    assert 30.0 <= water.bounds[3] - water.bounds[1] <= 60.0  # 30-60 m wide
    bridges = [o for o in s.objects if o.semantic == SemanticClass.BRIDGE]
    piers = [o for o in s.objects if o.semantic == SemanticClass.PIER]
    assert len(bridges) == 2 and len(piers) == 2
    assert sorted(-o.z_bottom for o in bridges) == [3.0, 7.0]  # clearances
    locks = [o for o in s.objects if o.semantic == SemanticClass.LOCK]
    gap = min(o.polygon().bounds[1] for o in locks if o.polygon().bounds[1] > 0) - max(
        o.polygon().bounds[3] for o in locks if o.polygon().bounds[3] < 0
    )
    assert gap == pytest.approx(16.0)
    assert s.depth_at(np.array([1800.0, -12.0])) == pytest.approx(1.0)


def test_world_by_path_same_hash(tmp_path):
    text = scenario_path("canal").read_text()
    p = tmp_path / "my_canal.toml"
    p.write_text(text)
    assert load_world(p).geometry_hash() == load_world("canal").geometry_hash()


def test_static_collider_respects_bridge_clearance():
    s = load_world("canal")
    col = StaticCollider(s)
    fp = hull_footprint(5.0, 2.8, np.array([1600.0, 0.0, 0.0]))  # right under bridge_low
    assert col.check(fp, air_draft_m=2.0, draft_m=0.5) is None
    hit = col.check(fp, air_draft_m=3.5, draft_m=0.5)
    assert hit is not None and hit.object_name == "bridge_low"
    assert grounding_contact(s, fp, np.array([1600.0, 0.0]), 0.5) is None
    assert grounding_contact(s, hull_footprint(5.0, 2.8, np.array([1800.0, -12.0, 0.0])), np.array([1800, -12]), 1.5)


def test_world_mesh_of_every_environment_is_closed():
    for name in ("lake", "port", "canal"):
        m = load_world(name).static_mesh()
        v = m.vertices_n[m.triangles]
        vec_area = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]).sum(axis=0)
        assert np.allclose(vec_area, 0.0, atol=1e-6 * len(v))
        vol = np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0
        assert vol > 0


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ({}, "world.water"),
        ({"water": {"box": [0, 0, 10, 10, 0], "circle": [0, 0, 3]}}, "exactly one"),
        ({"water": {"polygon": [[0, 0], [1, 1]]}}, "polygon"),
        ({"water": {"polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}}, "intersects itself"),
        (
            {
                "water": {"box": [0, 0, 10, 10, 0]},
                "objects": [{"name": "x", "class": "spaceship", "box": [0, 0, 1, 1, 0]}],
            },
            r"objects\[0\].class",
        ),  # fmt: skip
        ({"water": {"box": [0, 0, 10, 10, 0]}, "shoals": [{"box": [0, 0, 1, 1, 0]}]}, r"shoals\[0\].depth_m"),
        ({"water": {"box": [0, 0, 10, 10, 0]}, "wet": True}, "wet"),
        ({"pcg": {"segments": 3}, "depth_m": 4}, "replaces"),
    ],
)
def test_bad_world_tables(table, message):
    with pytest.raises(ValueError, match=message):
        build_world(table)


def test_yaml_scenario(tmp_path):
    pytest.importorskip("yaml")
    p = tmp_path / "pond.yaml"
    p.write_text("world:\n  water: {circle: [0, 0, 50]}\n  depth_m: 3\nvessels:\n  - {type: milliampere}\n")
    s = load_world(p)
    assert s.name == "pond" and s.depth_at(np.zeros(2)) == pytest.approx(3.0)


def test_world_environment_reference(tmp_path):
    p = tmp_path / "trip.toml"
    p.write_text('[world]\nenvironment = "canal"\n[[vessels]]\ntype = "milliampere"\n')
    assert load_world(p).geometry_hash() == load_world("canal").geometry_hash()
    loop = tmp_path / "loop.toml"
    loop.write_text(f'[world]\nenvironment = "{loop}"\n')
    with pytest.raises(ValueError, match="loop"):
        load_world(loop)
    with pytest.raises(ValueError, match="whole world"):
        build_world({"environment": "lake", "depth_m": 3})


def test_check_batch_matches_single_checks():
    from asvsim.world.pcg import generate_port

    for scene in (load_world("canal"), generate_port(segments=6, seed=3).scene):
        col = StaticCollider(scene)
        rng = np.random.default_rng(1)
        x0, y0, x1, y1 = scene.water_polygon().bounds
        eta = np.c_[rng.uniform(x0, x1, 400), rng.uniform(y0 - 5, y1 + 5, 400), rng.uniform(-3, 3, 400)]
        fps = hull_footprint(5.0, 2.8, eta)
        hit, obj, grounded = col.check_batch(fps, 3.5, 1.2)
        for k in range(len(eta)):
            single = col.check(fps[k], 3.5, 1.2)
            ground = grounding_contact(scene, fps[k], eta[k, :2], 1.2)
            assert (single is not None) == (obj[k] >= 0)
            assert (ground is not None) == grounded[k]
            assert hit[k] == (single is not None or ground is not None)
        assert hit.any() and (~hit).any()
