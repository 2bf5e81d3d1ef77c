"""OSM PBF input: a .pbf encoded by hand (`osmpbf`) builds the same world as the same data as OSM XML.

Data: a basin (natural=water, x, y in [-100, 100] m), a pier (line), a quay (line), a building
(4 levels), a red can buoy and a green starboard buoy (OpenSeaMap seamark tags), a tagged node
that is nothing asvsim uses, around the origin O of `chartcells`.
"""

from __future__ import annotations

import numpy as np
import pytest
from chartcells import LAT0, LON0, ll, ned
from osmpbf import OsmData, varint, write_pbf, write_xml, zigzag

from asvsim.world.charts import ChartOptions, build_chart_world
from asvsim.world.charts.reader import read_source
from asvsim.world.scene import SemanticClass


def harbour_data() -> OsmData:
    d = OsmData()
    pts = {
        1: (-100, -100), 2: (-100, 100), 3: (100, 100), 4: (100, -100),  # basin
        5: (0, -100), 6: (0, -60),  # pier
        11: (-150, -150), 12: (-150, -130), 13: (-130, -130), 14: (-130, -150),  # building
        21: (-100, 0), 22: (-60, 0),  # quay
    }  # fmt: skip
    for i, (x, y) in pts.items():
        lon, lat = ll(x, y)
        d.node(i, lat, lon)
    for i, (x, y, tags) in {
        31: (20, -20, {"seamark:type": "buoy_lateral", "seamark:buoy_lateral:colour": "red",
                       "seamark:buoy_lateral:shape": "can", "name": "R1"}),
        32: (20, 20, {"seamark:type": "buoy_lateral", "seamark:buoy_lateral:category": "starboard", "name": "G1"}),
        33: (-20, 40, {"amenity": "bench"}),
    }.items():  # fmt: skip
        lon, lat = ll(x, y)
        d.node(i, lat, lon, tags)
    d.way(101, [1, 2, 3, 4, 1], {"natural": "water", "name": "Basin"})
    d.way(102, [5, 6], {"man_made": "pier", "name": "Jetty"})
    d.way(104, [11, 12, 13, 14, 11], {"building": "yes", "building:levels": "4", "name": "Shed"})
    d.way(105, [21, 22], {"man_made": "quay", "name": "Quay"})
    return d


def test_wire_format_primitives():
    assert varint(0) == b"\x00" and varint(1) == b"\x01" and varint(300) == b"\xac\x02"
    assert [zigzag(n) for n in (0, -1, 1, -2, 2147483647, -2147483648)] == [0, 1, 2, 3, 4294967294, 4294967295]


@pytest.mark.parametrize("plain_tagged_nodes", [True, False])
def test_pbf_world_equals_xml_world(tmp_path, plain_tagged_nodes):
    data = harbour_data()
    pbf = write_pbf(data, tmp_path / "harbour.osm.pbf", plain_tagged_nodes)
    xml = write_xml(data, tmp_path / "harbour.osm")
    src = read_source(pbf)
    assert src.format == "osm" and src.info["driver"] == "OSM"
    assert sum(src.layer_counts().values()) == sum(read_source(xml).layer_counts().values()) > 0
    opts = ChartOptions(origin=(LAT0, LON0), bbox=(*ll(-200, -200)[::-1], *ll(200, 200)[::-1]))
    wp, wx = build_chart_world([pbf], opts), build_chart_world([xml], opts)
    assert wp.counts == wx.counts
    c = wp.counts
    assert (c["water_areas"], c["quays"], c["buildings"], c["buoys"], c["land_polygons"]) == (1, 2, 1, 2, 1)
    assert wp.unused == wx.unused and sum(wp.unused.values()) >= 1  # the bench
    a, b = wp.scene.objects, wx.scene.objects
    assert [(o.name, o.semantic, o.instance_id) for o in a] == [(o.name, o.semantic, o.instance_id) for o in b]
    for oa, ob in zip(a, b, strict=True):
        np.testing.assert_allclose(oa.footprint_n, ob.footprint_n, atol=1e-6)
        assert (oa.z_top, oa.z_bottom) == (ob.z_top, ob.z_bottom)
        assert oa.albedo == ob.albedo
    s = wp.scene
    assert s.object_by_name("Jetty").semantic == SemanticClass.JETTY
    assert s.object_by_name("Quay").semantic == SemanticClass.QUAY_WALL
    assert s.object_by_name("Shed").z_top == pytest.approx(-12.0)  # 4 levels x 3 m
    assert s.object_by_name("land_1").polygon().area == pytest.approx(400 * 400 - 200 * 200, rel=1e-3)
    r1, g1 = s.object_by_name("R1"), s.object_by_name("G1")
    assert r1.albedo[0] > r1.albedo[1] and g1.albedo[1] > g1.albedo[0]
    # Positions to centimetres after projection (1e-7 degrees is 1.1 cm: the nodes were rounded to it).
    np.testing.assert_allclose(np.asarray(r1.polygon().centroid.coords[0]), ned(*ll(20, -20)), atol=0.02)
    shed = np.asarray(s.object_by_name("Shed").footprint_n)
    np.testing.assert_allclose(shed.min(axis=0), [-150.0, -150.0], atol=0.02)
    np.testing.assert_allclose(shed.max(axis=0), [-130.0, -130.0], atol=0.02)
    assert wp.summary()["hash"] != wx.summary()["hash"]  # different files, different content hash
