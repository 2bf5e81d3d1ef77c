"""Chart worlds (issue 16 §4): build time of a harbour-scale and an approach-scale S-57 cell, cached load,
LiDAR rays/s and camera frames/s in the chart world against the port world (same run, same rays / views).

The cells are synthetic, written by GDAL's S-57 writer (`asvsim.world.charts.s57write`) from a seeded
generator: depth tiles with subdivided edges, noisy islands, buildings on them, buoys, quays and soundings.

    PYTHONPATH=src python benchmarks/bench_charts.py [--quick] [--camera-only]

The camera section renders the same view with the renderer unculled (as before issue 16's culling),
with exact culling only, and with the default (culling + level of detail), interleaved in rounds.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from asvsim.world.charts import ChartOptions, build_chart_world, load_chart_world
from asvsim.world.charts.s57write import synthetic_cell


def write_cell(path: Path, half_m: float, tiles: int, islands: int, buoys: int, soundings: int, seed: int) -> Path:
    """A synthetic cell over [-half_m, half_m]^2 (see `asvsim.world.charts.s57write.synthetic_cell`)."""
    return synthetic_cell(path, half_m, tiles, islands, buoys, soundings, seed)


def lidar_rays_per_s(scene, rep: int) -> float:
    """Median rays/s of 64 x 4096 rays from a 5 m mast at the world origin (static scene)."""
    from asvsim.sensors.frames import BodyPose, SensorMount
    from asvsim.sensors.lidar import Lidar, LidarCfg
    from asvsim.sensors.raycast import SceneCaster

    caster = SceneCaster(scene.static_mesh())
    lidar = Lidar(LidarCfg(channels=64, measurements_per_cycle=4096, range_m=1000.0,
                           vertical_fov_upper_rad=math.radians(10), vertical_fov_lower_rad=math.radians(-10),
                           mount=SensorMount(p_bs_b=(0.0, 0.0, -5.0))))  # fmt: skip
    o, d, _, _ = lidar.rays_n(BodyPose.from_eta(np.array([[1.0, 1.0, 0.3]])))
    o, d = o.reshape(-1, 3), d.reshape(-1, 3)
    caster.cast(o, d, 1000.0)
    ts = []
    for _ in range(rep):
        t = time.perf_counter()
        caster.cast(o, d, 1000.0)
        ts.append(time.perf_counter() - t)
    return len(o) / float(np.median(ts))


#: Camera renderer variants: the renderer before culling, exact culling only, and the default
#: (exact culling + level of detail at `DEFAULT_LOD_PX`).
CAMERA_VARIANTS = ("unculled", "culled_exact", "default")


def camera_fps(scenes: dict, rounds: int, frames: int) -> dict:
    """Frames/s of the 256 x 144 front camera (colour + depth + segmentation) at the world origin.

    Every round renders `frames` frames with each (world, variant) in turn (interleaved, so the load
    of other processes falls on all alike) and keeps the median frame time per round. Returns per
    (world, variant) the fps of every round and the static triangles drawn, and per variant the
    ratio port / chart of every round, and the seconds each renderer took to set up (context,
    static mesh upload, chunks and levels of detail).
    """
    from asvsim.sensors.camera.render import DEFAULT_LOD_PX, Renderer
    from asvsim.sensors.camera.sensor import SEG_SKY, SEG_WATER, CameraRig, mesh_ids_albedo

    settings = {"unculled": {"cull": False, "lod_px": None}, "culled_exact": {"cull": True, "lod_px": None},
                "default": {"cull": True, "lod_px": DEFAULT_LOD_PX}}  # fmt: skip
    eta = np.array([1.0, 1.0, 0.3])
    jobs = []
    setup_s: dict[str, float] = {}
    for world, scene in scenes.items():
        mesh = scene.static_mesh()
        rig = CameraRig(mesh, scene.objects)
        view = rig.view("front_center", eta)
        ids, albedo = mesh_ids_albedo(mesh, scene.objects)
        for variant in CAMERA_VARIANTS:
            t = time.perf_counter()
            r = Renderer(view.width, view.height, origin_n=rig.origin_n, **settings[variant])
            r.set_static(mesh, ids, albedo, objects=scene.objects)
            setup_s[f"{world}/{variant}"] = round(time.perf_counter() - t, 2)
            r.render(view, light=rig.lighting, water_id=SEG_WATER, sky_id=SEG_SKY)
            jobs.append((world, variant, r, view, rig.lighting))
    fps: dict[str, list[float]] = {f"{w}/{v}": [] for w, v, *_ in jobs}
    tris: dict[str, int] = {}
    for _ in range(rounds):
        for world, variant, r, view, light in jobs:
            ts = []
            for k in range(frames):
                t = time.perf_counter()
                r.render(view, light=light, time_s=0.1 * k, water_id=SEG_WATER, sky_id=SEG_SKY)
                ts.append(time.perf_counter() - t)
            fps[f"{world}/{variant}"].append(round(1.0 / float(np.median(ts)), 1))
            tris[f"{world}/{variant}"] = r.last_drawn_triangles
    for *_, r, _v, _l in jobs:
        r.release()
    worlds = list(scenes)
    out: dict = {"fps": fps, "triangles_drawn": tris, "renderer_setup_s": setup_s}
    if len(worlds) == 2:
        a, b = worlds
        out["ratio_port_over_chart"] = {
            v: [round(p / c, 2) for p, c in zip(fps[f"{a}/{v}"], fps[f"{b}/{v}"], strict=True)] for v in CAMERA_VARIANTS
        }
        out["speedup_chart_over_unculled"] = {
            v: [round(n / o, 2) for n, o in zip(fps[f"{b}/{v}"], fps[f"{b}/unculled"], strict=True)]
            for v in CAMERA_VARIANTS[1:]
        }  # fmt: skip
    return out


def _range(xs: list[float]) -> list[float]:
    return [min(xs), max(xs)]


def main(quick: bool = False, camera_only: bool = False) -> dict:
    from asvsim.world.environments import load_world

    out: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        cells = {
            "harbour": write_cell(Path(tmp) / "SYNHARB1.000", 750.0, 6, 12, 150, 5_000, 1),
            "approach": write_cell(Path(tmp) / "SYNAPPR1.000", 4000.0, 14, 120, 2500, 150_000, 2),
        }
        for key, cell in ({} if camera_only else cells).items():
            t = time.perf_counter()
            world = build_chart_world([cell], ChartOptions())
            build_s = time.perf_counter() - t
            t = time.perf_counter()
            mesh = world.scene.static_mesh()
            mesh_s = time.perf_counter() - t
            cache = Path(tmp) / "cache"
            load_chart_world([cell], ChartOptions(), cache_dir=cache)  # store
            t = time.perf_counter()
            _w, cached = load_chart_world([cell], ChartOptions(), cache_dir=cache)
            load_s = time.perf_counter() - t
            s = world.summary()
            out[key] = {
                "file_MB": round(cell.stat().st_size / 1e6, 2), "features": 0,
                "objects": s["objects"], "buoys": s["buoys"], "land_polygons": s["land_polygons"],
                "depth_areas": s["depth_areas"], "buildings": s["buildings"], "extent_m": s["extent_m"],
                "build_s": round(build_s, 2), "static_mesh_s": round(mesh_s, 2), "cached_load_s": round(load_s, 3),
                "cached": cached, "triangles": int(len(mesh.triangles)),
            }  # fmt: skip
            from asvsim.world.charts.reader import read_source

            out[key]["features"] = len(read_source(cell).features)
        rep = 3 if quick else 7
        approach = load_chart_world([cells["approach"]], ChartOptions(), cache_dir=Path(tmp) / "cache")[0].scene
        port = load_world("port")
        if camera_only:
            rep = 7  # the camera section below only
        else:
            out["lidar_rays_per_s_port"] = round(lidar_rays_per_s(port, rep))
            out["lidar_rays_per_s_approach"] = round(lidar_rays_per_s(approach, rep))
            lidar_ratio = out["lidar_rays_per_s_port"] / out["lidar_rays_per_s_approach"]
            out["lidar_ratio_port_over_chart"] = round(lidar_ratio, 2)
        try:
            cam = camera_fps({"port": port, "approach": approach}, rounds=min(rep, 7), frames=15)
            out["camera"] = cam
            out["camera_fps_range"] = {k: _range(v) for k, v in cam["fps"].items()}
            out["camera_ratio_port_over_chart_range"] = {k: _range(v) for k, v in cam["ratio_port_over_chart"].items()}
            out["camera_speedup_range"] = {k: _range(v) for k, v in cam["speedup_chart_over_unculled"].items()}
        except Exception as exc:  # no EGL context on this machine
            out["camera"] = f"not measured: {exc}"
    return out


if __name__ == "__main__":
    print(json.dumps(main("--quick" in sys.argv, "--camera-only" in sys.argv), indent=1))
