"""Video benchmark (`python benchmarks/bench_video.py`): composing and encoding 1280 x 720 frames.

Measures, on one thread, the composite of the port scenario with a LiDAR and a radar attached
(map, detail map, radar PPI, HUD), the H.264 encoding of those pictures, and both together, in
frames per second; and the extra wall time a 60 s run recorded at 10 fps costs over the same run
without a video.
"""

from __future__ import annotations

import os
import tempfile
import time
from typing import Any

import numpy as np


def _port_sim() -> Any:
    from asvsim.sensors.lidar import Lidar
    from asvsim.sensors.lidar_cfg import LidarCfg
    from asvsim.sensors.radar import Radar
    from asvsim.sensors.radar_cfg import RadarCfg
    from asvsim.sim import Simulator

    sim = Simulator.from_scenario("port", seed=0)
    ego = sim.vessel_names[0]
    sim.attach_sensor(ego, Lidar(LidarCfg()))
    sim.attach_sensor(ego, Radar(RadarCfg(), rng=np.random.default_rng(0)))
    sim.set_controls(ego, 0.8, 0.55)
    return sim


def run_benchmark(frames: int = 120, size: tuple[int, int] = (1280, 720), run_s: float = 60.0) -> dict[str, Any]:
    """The benchmark's numbers (frames per second; seconds for the 60 s run)."""
    from asvsim.viz.composite import Compositor
    from asvsim.viz.frame import from_simulator
    from asvsim.viz.recorder import SimVideoRecorder, sensor_data
    from asvsim.viz.video import VideoWriter

    sim = _port_sim()
    ego = sim.vessel_names[0]
    comp = Compositor(sim.scene, size, detail_span_m=100.0)
    pictures, inputs = [], []
    for _ in range(frames):
        sim.step(10)
        d = sensor_data(sim, ego)
        inputs.append(from_simulator(sim, ego, lidar=d["lidar"], radar=d["radar"]))
    t0 = time.perf_counter()
    for f in inputs:
        pictures.append(comp.compose(f))
    compose_s = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        with VideoWriter(os.path.join(tmp, "b.mp4"), 10, size) as w:
            for p in pictures:
                w.write(p)
        encode_s = time.perf_counter() - t0
        # A 60 s run of the port with LiDAR and radar, without and with a 10 fps video.
        base = _port_sim()
        t0 = time.perf_counter()
        base.run_for(run_s)
        run_plain_s = time.perf_counter() - t0
        rec_sim = _port_sim()
        t0 = time.perf_counter()
        rec = SimVideoRecorder(rec_sim, os.path.join(tmp, "run.mp4"), fps=10, size=size)
        rec.capture()
        while rec_sim.time_s < run_s - 1e-9:
            rec_sim.step(rec.steps_to_next_frame())
            rec.capture()
        rec.close()
        run_video_s = time.perf_counter() - t0
    return {
        "size": list(size),
        "frames": frames,
        "compose_fps": round(frames / compose_s, 1),
        "encode_fps": round(frames / encode_s, 1),
        "compose_and_encode_fps": round(frames / (compose_s + encode_s), 1),
        "run_60s_plain_s": round(run_plain_s, 2),
        "run_60s_with_video_s": round(run_video_s, 2),
        "video_extra_s": round(run_video_s - run_plain_s, 2),
        "video_frames": rec.frames,
    }
