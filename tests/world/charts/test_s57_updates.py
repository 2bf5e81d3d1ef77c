"""S-57 update files that delete and modify features (RUIN 2 / 3, RVER), and updates that cannot apply.

The update records are written by GDAL's S-57 writer with the target's record id; the writer of
`asvsim.world.charts.s57write` then sets their RUIN and RVER in the file (GDAL's writer writes only
inserts). GDAL's reader applies them; the chart reader checks them first.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import shapely
from chartcells import LAT0, LON0, ll, ned, write_harbour

from asvsim.world.charts import ChartOptions, build_chart_world
from asvsim.world.charts.iso8211 import dsid_text, record_keys
from asvsim.world.charts.reader import ChartError, read_source
from asvsim.world.charts.s57write import PRIM_AREA, PRIM_POINT, S57CellWriter

OPTS = ChartOptions(origin=(LAT0, LON0))


def scene_objects(world):
    return world.scene.objects


def feature(src, name: str):
    return next(f for f in src.features if f.attrs.get("OBJNAM") == name)


@pytest.fixture(name="cell")
def cell_fixture(tmp_path):
    """The harbour cell with its update .001 (inserts U1 and UB)."""
    return write_harbour(tmp_path / "TSTUPDT1.000")


def test_delete_and_modify(cell):
    before = read_source(cell)
    s2, p1, wh = feature(before, "Starboard 2"), feature(before, "Port 1"), feature(before, "Warehouse")
    u1, ub = feature(before, "U1"), feature(before, "UB")  # inserted by .001
    assert {f.attrs["RVER"] for f in (s2, p1, wh, u1, ub)} == {1}
    with S57CellWriter(cell.with_suffix(".002"), update_number=2, first_record_id=6000) as u:
        u.delete_feature("BOYLAT", s2.attrs["RCID"], 1, PRIM_POINT)
        u.delete_feature("BUISGL", ub.attrs["RCID"], 1, PRIM_POINT)  # a feature of the previous update
        u.modify_feature("BOYLAT", p1.attrs["RCID"], 1, PRIM_POINT, OBJNAM="Port 1A", COLOUR=["4"])
        u.modify_feature("BUISGL", wh.attrs["RCID"], 1, PRIM_AREA, HEIGHT=22.0)
        u.add_point("BOYLAT", ll(60, 120), BOYSHP=1, CATLAM=2, COLOUR=["4"], OBJNAM="U2")
    # The records in the file: RUIN and RVER as written, the insert untouched.
    keys = {k.rcid: k for k in record_keys(cell.with_suffix(".002")) if k.tag == "FRID"}
    assert (keys[s2.attrs["RCID"]].ruin, keys[s2.attrs["RCID"]].rver) == (2, 2)
    assert (keys[p1.attrs["RCID"]].ruin, keys[p1.attrs["RCID"]].rver) == (3, 2)
    assert sorted(k.ruin for k in keys.values()) == [1, 2, 2, 3, 3]
    assert dsid_text(cell.with_suffix(".002"))["UPDN"] == "2"

    src = read_source(cell)
    assert src.info["updates"] == [
        {"file": "TSTUPDT1.001", "update": 1, "inserted": 2, "deleted": 0, "modified": 0},
        {"file": "TSTUPDT1.002", "update": 2, "inserted": 1, "deleted": 2, "modified": 2},
    ]
    names = {f.attrs.get("OBJNAM") for f in src.features}
    assert "Starboard 2" not in names and "UB" not in names and "Port 1" not in names
    assert {"Port 1A", "U2", "U1", "Warehouse"} <= names
    p1a = feature(src, "Port 1A")
    assert p1a.attrs["RCID"] == p1.attrs["RCID"] and p1a.attrs["RVER"] == 2
    assert p1a.attrs["COLOUR"] == ["4"] and p1a.attrs["BOYSHP"] == 2  # untouched attributes stay
    assert shapely.equals_exact(p1a.geometry, p1.geometry, 1e-12)  # and so does the geometry
    assert feature(src, "Warehouse").attrs["HEIGHT"] == pytest.approx(22.0)

    shutil.move(cell.with_suffix(".002"), cell.parent / "held.002")
    w0 = build_chart_world([cell], OPTS)
    shutil.move(cell.parent / "held.002", cell.with_suffix(".002"))
    w = build_chart_world([cell], OPTS)
    assert w.counts["buoys"] == w0.counts["buoys"]  # one deleted, one inserted
    assert "Starboard 2" in {o.name for o in w0.scene.objects} - {o.name for o in scene_objects(w)}
    assert w.counts["buildings"] == w0.counts["buildings"] - 1
    scene = w.scene
    port = scene.object_by_name("Port 1A")
    assert port.albedo == pytest.approx(scene.object_by_name("Starboard 1").albedo)  # now green
    np.testing.assert_allclose(shapely.centroid(port.polygon()).coords[0], ned(*ll(-50, 60)), atol=0.01)
    assert scene.object_by_name("Warehouse").z_top == pytest.approx(-22.0)
    assert w0.scene.object_by_name("Warehouse").z_top == pytest.approx(-10.0)  # the default height before
    assert w.hash != w0.hash


def test_modify_twice_in_two_updates(cell):
    p1 = feature(read_source(cell), "Port 1")
    rcid = p1.attrs["RCID"]
    with S57CellWriter(cell.with_suffix(".002"), update_number=2, first_record_id=6000) as u:
        u.modify_feature("BOYLAT", rcid, 1, PRIM_POINT, OBJNAM="Port 1B")
    with S57CellWriter(cell.with_suffix(".003"), update_number=3, first_record_id=7000) as u:
        u.modify_feature("BOYLAT", rcid, 2, PRIM_POINT, OBJNAM="Port 1C", COLOUR=["1"])
    src = read_source(cell)
    f = next(f for f in src.features if f.attrs.get("RCID") == rcid and f.layer == "BOYLAT")
    assert (f.attrs["OBJNAM"], f.attrs["COLOUR"], f.attrs["RVER"]) == ("Port 1C", ["1"], 3)
    assert [u["modified"] for u in src.info["updates"]] == [0, 1, 1]


@pytest.mark.parametrize(
    "case, message",
    [
        ("missing", "deletes feature record RCID 9999, which the cell does not have"),
        ("twice", "which the cell does not have (deleted or never inserted)"),
        ("rver", "with RVER 3; the record is at version 1, so the update must have RVER 2"),
        ("updn", "update number (DSID UPDN) is '5', the file name says 2"),
        ("insert", "inserts isolated node record RCID 1, which the cell already has"),
    ],
)
def test_updates_that_do_not_apply_are_errors(cell, case, message):
    src = read_source(cell)
    s2 = feature(src, "Starboard 2")
    rcid = s2.attrs["RCID"]
    path = cell.with_suffix(".002")
    if case == "missing":
        with S57CellWriter(path, update_number=2, first_record_id=6000) as u:
            u.delete_feature("BOYLAT", 9999, 1, PRIM_POINT)
    elif case == "twice":
        with S57CellWriter(path, update_number=2, first_record_id=6000) as u:
            u.delete_feature("BOYLAT", rcid, 1, PRIM_POINT)
        with S57CellWriter(cell.with_suffix(".003"), update_number=3, first_record_id=7000) as u:
            u.delete_feature("BOYLAT", rcid, 2, PRIM_POINT)
    elif case == "rver":
        with S57CellWriter(path, update_number=2, first_record_id=6000) as u:
            u.modify_feature("BOYLAT", rcid, 2, PRIM_POINT, OBJNAM="X")
    elif case == "updn":
        with S57CellWriter(path, update_number=5, first_record_id=6000) as u:
            u.add_point("BOYLAT", ll(60, 120), OBJNAM="U5")
    else:  # an insert reusing a record id of the base cell
        with S57CellWriter(path, update_number=2, first_record_id=1) as u:
            u.add_point("BOYLAT", ll(60, 120), OBJNAM="U5")
    with pytest.raises(ChartError, match="TSTUPDT1.00[23]") as err:
        build_chart_world([cell], OPTS)
    assert message in str(err.value)


def test_writer_checks_its_update_arguments(tmp_path):
    with S57CellWriter(tmp_path / "BADUPD01.001", update_number=1) as u:
        with pytest.raises(ValueError, match="rver must be >= 1"):
            u.delete_feature("BOYLAT", 3, 0, PRIM_POINT)
        with pytest.raises(ValueError, match="at least one attribute"):
            u.modify_feature("BOYLAT", 3, 1, PRIM_POINT)
        u.delete_feature("BOYLAT", 3, 1, PRIM_POINT)
        with pytest.raises(ValueError, match="already updated in this file"):
            u.modify_feature("BOYLAT", 3, 1, PRIM_POINT, OBJNAM="x")
