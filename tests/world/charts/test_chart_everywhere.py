"""A chart world named in a scenario file drives every entry point: planners, the server, the dataset writer.

Issue 16 §4: `asvsim run`, `asvsim serve`, the dataset writer, the planners and the encounter suites accept
a scenario with `world = { chart = [...] }`. The harbour cell of `chartcells` (GDAL's own S-57 writer).
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
from chartcells import LAT0, LON0, harbour_cell_fixture, ll  # noqa: F401 (pytest fixture)

import asvsim.client as airsim
from asvsim.cli.main import main
from asvsim.rpc.server import RpcServer
from asvsim.rpc.service import ServeConfig, VesselService
from asvsim.rpc.settings import parse_settings


@pytest.fixture
def chart_scenario(harbour_cell, tmp_path):
    (tmp_path / harbour_cell.name).write_bytes(harbour_cell.read_bytes())
    sc = tmp_path / "harbour.toml"
    sc.write_text(
        f'name = "harbour"\nworld = {{ chart = ["{harbour_cell.name}"], origin = [{LAT0}, {LON0}], cache = false }}\n'
        "route = [[0.0, 60.0], [100.0, 200.0]]\n"
        '[[vessels]]\nname = "ego"\ntype = "milliampere"\npose = [0.0, -150.0, 90.0]\n'
    )
    return sc


@pytest.mark.slow
def test_dwa_sails_the_route_of_a_chart_scenario(chart_scenario, tmp_path, capsys):
    out_csv = tmp_path / "traj.csv"
    rc = main(["run", str(chart_scenario), "--planner", "dwa", "--json", "--no-plots", "--max-time", "400",
               "--out-dir", str(tmp_path / "run"), "--out", str(out_csv)])  # fmt: skip
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert rc == 0
    assert summary["planner"] == "dwa" and summary["waypoints"] == 2
    assert summary["waypoints_reached"] == 2 and summary["collisions"] == 0
    rows = list(csv.DictReader(out_csv.open()))
    x, y = float(rows[-1]["x_n_m"]), float(rows[-1]["y_n_m"])
    assert math.hypot(x - 100.0, y - 200.0) < 12.0  # reached the last waypoint (switch radius 2 L = 10 m)
    # it sailed in the chart's water: east of the quay face (y = -190) all the way
    assert min(float(r["y_n_m"]) for r in rows) > -190.0


def test_a_scenario_without_route_or_goal_is_refused_for_a_planner(harbour_cell, tmp_path, capsys):
    (tmp_path / harbour_cell.name).write_bytes(harbour_cell.read_bytes())
    sc = tmp_path / "noroute.toml"
    sc.write_text(f'world = {{ chart = ["{harbour_cell.name}"], cache = false }}\n[[vessels]]\ntype = "milliampere"\n')
    assert main(["run", str(sc), "--planner", "dwa", "--no-plots"]) == 2
    assert "route" in capsys.readouterr().err
    bad = tmp_path / "badroute.toml"
    bad.write_text('route = [[1.0, "x"]]\n' + sc.read_text())
    assert main(["run", str(bad), "--planner", "dwa"]) == 2
    assert "route: must be a list of [x, y] waypoints" in capsys.readouterr().err


def test_server_serves_a_chart_world(chart_scenario):
    settings = parse_settings(json.dumps({"SettingsVersion": 2.0, "SimMode": "Vessel", "Vehicles": {
        "ego": {"VehicleType": "MilliAmpere", "X": 0.0, "Y": 0.0, "Z": 0.0, "Yaw": 0.0,
                "Sensors": {"Gps": {"SensorType": 3, "Enabled": True}}}}}))  # fmt: skip
    service = VesselService(ServeConfig(settings=settings, scenario=chart_scenario, clock="lockstep"))
    server = RpcServer("127.0.0.1", 0)
    service.bind(server)
    address = server.start()
    service.start()
    try:
        c = airsim.VesselClient(port=address[1], timeout_value=30)
        c.confirmConnection()
        names = c.simListSceneObjects(".*")
        assert "Main quay" in names and "Pier" in names
        quay = c.simGetObjectPose("Main quay")
        assert not math.isnan(quay.position.x_val)
        c.simContinueForTime(6.0)  # the GNSS accuracy converges to a 3-D fix within ~4 s
        gps = c.getGpsData("Gps", "ego")
        assert gps.is_valid
        # the player start (0, -150) of the chart's frame, at its real latitude and longitude (GNSS noise: metres)
        lon, lat = ll(0.0, -150.0)
        assert gps.gnss.geo_point.latitude == pytest.approx(lat, abs=5e-5)
        assert gps.gnss.geo_point.longitude == pytest.approx(lon, abs=1e-4)
    finally:
        server.stop()
        service.stop()


def test_dataset_writer_takes_a_chart_scenario(chart_scenario, tmp_path, capsys):
    out = tmp_path / "ds"
    rc = main(["dataset", "--scenario", str(chart_scenario), "--frames", "2", "--out", str(out), "--width", "64",
               "--height", "48", "--no-radar", "--no-lidar", "--quiet", "--json"])  # fmt: skip
    assert rc == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["scenario"] == str(chart_scenario)
    coco = json.loads((out / "annotations" / "coco.json").read_text())
    assert len(coco["images"]) == 2
    # the colour map lists the chart's own objects by name
    cmap = (out / "segmentation_colormap_list.csv").read_text()
    assert "Main quay" in cmap and "West shore" in cmap
    assert np.isfinite(json.loads(capsys.readouterr().out.strip().splitlines()[-1])["frames"])


def test_build_reports_each_stage_for_a_progress_bar(harbour_cell, tmp_path):
    from asvsim.world.charts import ChartOptions, build_chart_world, load_chart_world
    from asvsim.world.charts.build import build_stages

    stages: list[str] = []
    build_chart_world([harbour_cell], ChartOptions(origin=(LAT0, LON0)), progress=stages.append)
    assert len(stages) == build_stages([harbour_cell]) == 3
    assert stages[0] == f"read {harbour_cell.name}" and stages[1].endswith(" objects")
    stages.clear()
    load_chart_world([harbour_cell], ChartOptions(origin=(LAT0, LON0)), cache_dir=tmp_path, progress=stages.append)
    assert len(stages) == 3
    stages.clear()
    world, cached = load_chart_world([harbour_cell], ChartOptions(origin=(LAT0, LON0)), cache_dir=tmp_path,
                                     progress=stages.append)  # fmt: skip
    assert cached and stages == []  # a cached world has no build stages
