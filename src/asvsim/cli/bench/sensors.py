"""`asvsim bench sensors`: LiDAR ray throughput and radar frame times (figures, never asserted).

Scene: the bundled `port` world (static mesh, built once) plus 20 vessel hulls (rebuilt per update).
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable

import numpy as np

from asvsim.sensors.frames import BodyPose, SensorMount
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sensors.radar.config import ClutterCfg, RadarCfg
from asvsim.sensors.radar.psf import render_cartesian
from asvsim.sensors.radar.sensor import Radar, RadarRenderer
from asvsim.sensors.raycast import SceneCaster
from asvsim.world.environments import load_world
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh, hull_mesh


def _times_ms(fn: Callable[[], object], repeat: int, warmup: int = 1) -> np.ndarray:
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return np.asarray(times) * 1e3


def _median_ms(fn: Callable[[], object], repeat: int, warmup: int = 1) -> float:
    return float(np.median(_times_ms(fn, repeat, warmup)))


def _hulls(n: int, rng: np.random.Generator, base: int) -> TriangleMesh:
    eta = np.column_stack([rng.uniform(50, 900, n), rng.uniform(-300, 300, n), rng.uniform(-math.pi, math.pi, n)])
    return TriangleMesh.concatenate([hull_mesh(20.0, 5.0, 3.0, eta[i], 1.5, base + i) for i in range(n)])


def run_benchmark(quick: bool = False, quiet: bool = False) -> dict:
    """Measure the figures of issue 4 (`quick` shortens the repeats; `quiet`: no progress bar)."""
    from asvsim.viz.progress import progress_bar

    bar = progress_bar(4, desc="bench sensors", unit="stage", quiet=quiet)
    rep = 3 if quick else 15
    rng = np.random.default_rng(0)
    scene = load_world("port")
    static = scene.static_mesh()
    objects = list(scene.objects) + [SceneObject(10_000 + i, f"vessel_{i}", SemanticClass.VESSEL) for i in range(20)]
    hulls = _hulls(20, rng, len(scene.objects))
    caster = SceneCaster(static)
    caster.set_dynamic(hulls)
    pose = BodyPose.from_eta(np.array([[0.0, 0.0, 0.3]]))
    out: dict = {"cpu_count": os.cpu_count(), "static_triangles": int(len(static.triangles)),
                 "dynamic_triangles": int(len(hulls.triangles))}  # fmt: skip

    # raw throughput: 1M rays (64 channels x 16384 azimuths) from a mast, static + 20 hulls
    big = Lidar(LidarCfg(channels=64, measurements_per_cycle=16384, range_m=1000.0,
                         vertical_fov_upper_rad=math.radians(10), vertical_fov_lower_rad=math.radians(-10),
                         mount=SensorMount(p_bs_b=(0.0, 0.0, -5.0))))  # fmt: skip
    o, d, _, _ = big.rays_n(pose)
    o, d = o.reshape(-1, 3), d.reshape(-1, 3)
    n_rays = len(o)
    t = _times_ms(lambda: caster.cast(o, d, 1000.0), max(3, rep // 2))
    out["lidar_rays_per_s"] = round(n_rays / (float(np.median(t)) / 1e3))
    out["lidar_rays_per_s_best"] = round(n_rays / (float(t.min()) / 1e3))
    out["lidar_packets"] = caster.static.packets
    # the same cast with embreex's one-ray-at-a-time loop, measured in the same run (the reference)
    single = SceneCaster(static, packets=False)
    single.set_dynamic(hulls)
    t = _times_ms(lambda: single.cast(o, d, 1000.0), max(3, rep // 2))
    out["lidar_rays_per_s_single_ray"] = round(n_rays / (float(np.median(t)) / 1e3))
    threads = os.cpu_count() or 1
    if threads > 1:
        mt = SceneCaster(static, threads=threads)
        mt.set_dynamic(hulls)
        t = _times_ms(lambda: mt.cast(o, d, 1000.0), max(3, rep // 2))
        out[f"lidar_rays_per_s_{threads}_threads"] = round(n_rays / (float(np.median(t)) / 1e3))
        out[f"lidar_rays_per_s_{threads}_threads_best"] = round(n_rays / (float(t.min()) / 1e3))
        mt.close()
    out["lidar_hit_fraction"] = round(float(caster.cast(o, d, 1000.0).hit.mean()), 3)
    bar.update(1)

    # the paper's RL LiDAR: 8 channels x 450 = 3,600 rays, full measure() (labels, frames)
    rl_cfg = LidarCfg(channels=8, measurements_per_cycle=450, range_m=1000.0, horizontal_fov_start_rad=-math.pi,
                      horizontal_fov_end_rad=math.pi, vertical_fov_upper_rad=math.radians(-2),
                      vertical_fov_lower_rad=math.radians(-10), mount=SensorMount(p_bs_b=(0.0, 0.0, -3.2)))  # fmt: skip
    rl = Lidar(rl_cfg)
    out["lidar_3600_ms"] = round(_median_ms(lambda: rl.measure(caster, pose, objects), rep * 4), 3)
    o36, d36, _, _ = rl.rays_n(pose)
    out["lidar_3600_cast_only_ms"] = round(
        _median_ms(lambda: caster.cast(o36.reshape(-1, 3), d36.reshape(-1, 3), 1000.0), rep * 4), 3
    )
    out["dynamic_rebuild_20_hulls_ms"] = round(_median_ms(lambda: caster.set_dynamic(_hulls(20, rng, 11)), rep), 3)
    caster.set_dynamic(hulls)
    bar.update(1)

    # radar frames from points (PSF on the PPI grid + resampling; clutter and noise on / off)
    def pts(n: int) -> np.ndarray:
        r = 5000.0 * np.sqrt(rng.uniform(0.0, 1.0, n))
        th = rng.uniform(-math.pi, math.pi, n)
        return np.column_stack([r * np.cos(th), r * np.sin(th)])

    p100k, p3600 = pts(100_000), pts(3600)
    calm = ClutterCfg(sea_clutter=False, receiver_noise=False)
    r1024 = RadarRenderer(RadarCfg(image_size_px=1024, clutter=calm))
    r512 = RadarRenderer(RadarCfg(image_size_px=512, clutter=calm))
    out["radar_ms_100k_points_G1024"] = round(_median_ms(lambda: r1024.render(p100k), rep), 2)
    out["radar_ms_3600_points_G512"] = round(_median_ms(lambda: r512.render(p3600), rep), 2)
    full = RadarRenderer(RadarCfg(image_size_px=1024))
    g = np.random.default_rng(1)
    out["radar_ms_100k_points_G1024_clutter_noise"] = round(
        _median_ms(lambda: full.render(p100k, rng=g, antenna_height_m=5.0), rep), 2
    )
    out["radar_ms_100k_points_G1024_exact_cartesian"] = round(
        _median_ms(lambda: render_cartesian(p100k, image_size_px=1024, metres_per_pixel=10000 / 1024,
                                            beamwidth_rad=math.radians(1.8), pulse_length_s=0.08e-6),
                   max(2, rep // 5)), 1)  # fmt: skip
    bar.update(1)
    radar = Radar(RadarCfg(), rng=np.random.default_rng(2))
    out["radar_revolution_ms"] = round(_median_ms(lambda: radar.measure(caster, pose, objects), max(2, rep // 3)), 1)
    out["radar_revolution_rays"] = int(radar.scanner.cfg.n_rays)
    caster.close()
    bar.update(1)
    bar.close()
    return out


if __name__ == "__main__":
    import json

    print(json.dumps(run_benchmark(), indent=1))
