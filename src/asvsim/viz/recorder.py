"""Recording a video of a simulated run: `SimVideoRecorder` draws the composite of a `Simulator`
at a fixed simulated frame rate and writes it to an MP4.

    rec = SimVideoRecorder(sim, "out/run.mp4", fps=10)
    while running:
        sim.step(rec.steps_to_next_frame())   # or any step count; capture() draws when due
        rec.capture()
    rec.close()

Frames are due every 1 / fps simulated seconds from the time the recorder was made; the ego's
trail is kept (decimated to one point per frame), and the LiDAR / radar / camera panels show the
latest data of the ego's attached sensors of those kinds, if any.
"""

from __future__ import annotations

import math
import os
from collections import deque
from collections.abc import Mapping
from typing import Any

import numpy as np

from asvsim.viz.composite import Compositor
from asvsim.viz.frame import from_simulator
from asvsim.viz.topdown import View
from asvsim.viz.video import VideoWriter

#: Longest trail kept, frames.
TRAIL_FRAMES = 2000


def _latest(sensor: Any) -> Any:
    try:
        return sensor.data
    except Exception:  # noqa: BLE001 - a sensor without data yet draws nothing
        return None


def sensor_data(sim: Any, ego: str) -> dict[str, Any]:
    """The latest LiDAR, radar and camera data of the ego's attached sensors (absent kinds: None)."""
    from asvsim.sensors.lidar_data import LidarData
    from asvsim.sensors.radar_data import RadarData

    out: dict[str, Any] = {"lidar": None, "radar": None, "camera_rgb": None}
    for sensor in sim.sensors(ego).values():
        data = _latest(sensor)
        if isinstance(data, LidarData) and out["lidar"] is None:
            out["lidar"] = data
        elif isinstance(data, RadarData) and out["radar"] is None:
            out["radar"] = data
        elif isinstance(data, Mapping) and out["camera_rgb"] is None:
            for cap in data.values():
                rgb = getattr(cap, "rgb", None)
                if rgb is not None:
                    out["camera_rgb"] = rgb
                    break
    return out


class SimVideoRecorder:
    """Writes the composite of `sim` to `path` every 1 / fps simulated seconds.

    Args:
        sim: the simulator (read only).
        path: the .mp4 file.
        ego: the vessel followed by the HUD (default: the first).
        fps: frames per simulated second, 1 to 120 (the video plays at this rate: real time).
        size: picture (width, height), px.
        view: map view, "scene" or "follow".
        png_dir: also write PNG frames there.
        waypoints_n: (W, 2) waypoints to draw (default: the simulator's goal, if any).
    """

    def __init__(
        self,
        sim: Any,
        path: str | os.PathLike,
        *,
        ego: str | None = None,
        fps: float = 10.0,
        size: tuple[int, int] = (1280, 720),
        view: View = "scene",
        png_dir: str | os.PathLike | None = None,
        waypoints_n: np.ndarray | None = None,
    ) -> None:
        self.sim = sim
        self.ego = ego if ego is not None else sim.vessel_names[0]
        if self.ego not in sim.vessel_names:
            raise ValueError(f"video ego {self.ego!r} is not a vessel; vessels: {list(sim.vessel_names)}")
        length = float(sim.vessel_params(self.ego).length_m)
        self.compositor = Compositor(sim.scene, size, view=view, detail_span_m=max(40.0, 20.0 * length))
        self.writer = VideoWriter(path, fps, size, png_dir=png_dir)
        self.period_s = 1.0 / self.writer.fps
        self.waypoints_n = waypoints_n
        self._trail: deque[tuple[float, float]] = deque(maxlen=TRAIL_FRAMES)
        self._next_s = float(sim.time_s)

    @property
    def frames(self) -> int:
        """Frames written so far."""
        return self.writer.frames

    def steps_to_next_frame(self) -> int:
        """Physics steps until the next frame is due (at least 1)."""
        left = self._next_s - float(self.sim.time_s)
        return max(1, int(math.ceil(left / float(self.sim.physics_dt) - 1e-9)))

    def capture(self, *, plan_n: np.ndarray | None = None, notes: Mapping[str, str] | None = None) -> bool:
        """Draw and write a frame if one is due; returns True if it did."""
        t = float(self.sim.time_s)
        if t + 1e-9 < self._next_s:
            return False
        st = self.sim.vessel_state(self.ego)
        self._trail.append((float(st.eta_n[0]), float(st.eta_n[1])))
        data = sensor_data(self.sim, self.ego)
        frame = from_simulator(
            self.sim,
            self.ego,
            trail_n=np.asarray(self._trail),
            waypoints_n=self.waypoints_n,
            plan_n=plan_n,
            lidar=data["lidar"],
            radar=data["radar"],
            camera_rgb=data["camera_rgb"],
            notes=notes,
        )
        self.writer.write(self.compositor.compose(frame))
        while self._next_s <= t + 1e-9:
            self._next_s += self.period_s
        return True

    def close(self) -> None:
        """Finish the video file."""
        self.writer.close()
