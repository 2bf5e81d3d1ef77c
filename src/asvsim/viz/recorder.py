"""Recording a simulated run: `RunRecorder` samples a `Simulator` and feeds its sinks.

Each sample (`Capture`) goes to every sink: a video (`VideoSink`), an MCAP file
(`asvsim.viz.mcap_sink.McapSink`), a Rerun recording (`asvsim.viz.rerun_sink.RerunSink`).

    rec = RunRecorder(sim, [VideoSink(sim.scene, "out/run.mp4", fps=10)], rate_hz=10)
    while running:
        sim.step(rec.steps_to_next_frame())   # or any step count; capture() records when due
        rec.capture()
    rec.close()

Samples are due every 1 / rate_hz simulated seconds from the time the recorder was made; the
ego's trail is kept (one point per sample, the last `TRAIL_FRAMES`), and the latest data of the
ego's attached LiDAR, radar, camera, GNSS and IMU sensors go with each sample. `capture(values=...)`
adds named series (a planner's chosen speed, yaw rate and cost); with waypoints the recorder adds
the cross-track error to the current leg and "waypoint k reached" events, and `event(text)` notes
any other event for the next sample. The recorder reads the simulator through its public API only
and changes nothing in it.

Cost: the recording loop itself only gathers the sample (`asvsim.viz.sampling.FrameSampler`: poses
and hulls read from the world core, unmoved hulls kept; references to the sensors' latest data);
what the sinks need is worked out there, once per sample for all of them (`Capture.picture`,
`boxes`, `hull_style`, `lidar_packed`, `radar_picture`, `radar_jpeg`), on the writer thread, the
array work in compiled passes that release the GIL (`asvsim.viz.kernels`).
"""

from __future__ import annotations

import io
import math
import os
import queue
import threading
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, Protocol

import numpy as np

from asvsim.viz import palette
from asvsim.viz.composite import Compositor
from asvsim.viz.frame import FrameInputs, HullBoxes, lidar_points_xy
from asvsim.viz.kernels import hull_boxes, packed_points, radar_picture
from asvsim.viz.sampling import FrameSampler
from asvsim.viz.topdown import View
from asvsim.viz.video import VideoWriter, check_fps
from asvsim.world.scene import Scene

#: Longest trail kept, samples.
TRAIL_FRAMES = 2000
#: The sinks on the recording thread get the captures in groups of this many (in order): their code
#: then runs once warm for several samples instead of once, cold, after every simulation step (a
#: sample's messages cost several times more between steps than in a row).
INLINE_BATCH = 16
#: JPEG quality of recorded radar pictures.
JPEG_QUALITY = 85


def jpeg_bytes(rgb: np.ndarray, quality: int = JPEG_QUALITY) -> bytes:
    """(H, W, 3) uint8 as JPEG (Pillow)."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb)).save(buf, format="JPEG", quality=quality)
    return buf.getvalue()


def radar_products(image: np.ndarray, jpeg: bool = True) -> tuple[np.ndarray, bytes | None]:
    """(`kernels.radar_picture(image)`, its `jpeg_bytes` or None): the radar picture as recordings keep it.

    Both release the GIL (a compiled pass, Pillow's encoder), so they run on the recorder's picture
    thread beside the simulation.
    """
    pic = radar_picture(image)
    return pic, jpeg_bytes(pic) if jpeg else None


def detail_span_m(length_m: float) -> float:
    """Side of the detail map around a vessel of length `length_m`, m: 20 lengths, at least 40 m."""
    return max(40.0, 20.0 * float(length_m))


@dataclass(frozen=True)
class Capture:
    """One sample of a run: the frame to draw and the ego's sensor data of that moment.

    Attributes:
        frame: what the pictures show, without the LiDAR returns (`picture` has them: only the
            drawn sinks need them, so they are worked out there, not in the recording loop).
        lidar: the latest `LidarData` of the ego, or None.
        radar: the latest `RadarData`, or None.
        cameras: the latest `CameraData` per camera name.
        gnss: the latest GNSS data (latitude_deg, longitude_deg, altitude_m fields), or None.
        events: things that happened since the last sample ("collision with X", ...).
        imu: the latest IMU data (angular_velocity_b, linear_acceleration_b fields), or None.
        values: named scalar series of the moment (planner: chosen speed, yaw rate, cost,
            cross-track error; SI units as the names say).
    """

    frame: FrameInputs
    lidar: Any = None
    radar: Any = None
    cameras: Mapping[str, Any] = field(default_factory=dict)
    gnss: Any = None
    events: tuple[str, ...] = ()
    imu: Any = None
    values: Mapping[str, float] = field(default_factory=dict)
    #: (radar_picture, radar_jpeg) being made on the recorder's picture thread, or None (made here).
    radar_products: Future[tuple[np.ndarray, bytes | None]] | None = field(default=None, compare=False, repr=False)

    @cached_property
    def boxes(self) -> HullBoxes:
        """Oriented boxes around the frame's hulls (`frame.hull_boxes`, worked out once for all sinks)."""
        return hull_boxes(self.frame.hulls)

    @cached_property
    def hull_style(self) -> tuple[np.ndarray, list[str]]:
        """(N, 3) uint8 colours (the ego's, else its class's) and names of the frame's hulls.

        The same objects while the same hulls are shown (sinks may keep what they derive from them).
        """
        return hull_style(self.frame.ego_name, self.frame.hulls)

    @cached_property
    def radar_picture(self) -> np.ndarray | None:
        """The radar display as recordings keep it (`panels.radar_rgb`: RGB uint8), made once for all sinks."""
        if self.frame.radar_image is None:
            return None
        if self.radar_products is not None:
            return self.radar_products.result()[0]
        return radar_picture(self.frame.radar_image)

    @cached_property
    def lidar_packed(self) -> bytes | None:
        """The finite returns of `lidar` (first vessel) as `kernels.POINT` records, made once for all sinks."""
        if self.lidar is None:
            return None
        return packed_points(np.asarray(self.lidar.points_n)[0], np.asarray(self.lidar.semantic)[0])

    @cached_property
    def radar_jpeg(self) -> bytes | None:
        """`radar_picture` as JPEG (quality `JPEG_QUALITY`), made once for all sinks."""
        if self.frame.radar_image is not None and self.radar_products is not None:
            made = self.radar_products.result()[1]
            if made is not None:
                return made
        pic = self.radar_picture
        return None if pic is None else jpeg_bytes(pic)

    @cached_property
    def picture(self) -> FrameInputs:
        """`frame` with the LiDAR returns (x_n, y_n) of `lidar` filled in, for drawing."""
        if self.frame.lidar_points_n is not None or self.lidar is None:
            return self.frame
        return replace(self.frame, lidar_points_n=lidar_points_xy(self.lidar))


#: The last hull style: (ego, names, classes) -> (colours, names).
_STYLE: list[Any] = [None, (np.zeros((0, 3), np.uint8), [])]


def hull_style(ego: str, hulls: Sequence[Any]) -> tuple[np.ndarray, list[str]]:
    """(N, 3) uint8 map colours and the names of `hulls` (the ego in `palette.EGO`); the last kept."""
    names = [h.name for h in hulls]
    key = (ego, names, [h.semantic for h in hulls])
    last_key, last = _STYLE
    if key == last_key:
        return last
    colours = [palette.EGO if n == ego else palette.class_colour(h.semantic) for n, h in zip(names, hulls, strict=True)]
    style = (np.asarray(colours, np.uint8).reshape(-1, 3), names)
    _STYLE[:] = [key, style]
    return style


class NewData:
    """Remembers which sensor data objects a sink has already recorded.

    A sensor keeps its last data between updates, so each scan is recorded once, with the first
    sample after it.
    """

    def __init__(self) -> None:
        self._last: dict[str, Any] = {}

    def __call__(self, key: str, data: Any) -> bool:
        """True if `data` (not None) was not seen under `key` before."""
        if data is None or self._last.get(key) is data:
            return False
        self._last[key] = data
        return True


class Sink(Protocol):
    """Where captures go.

    A sink may also have `flush()` (send what it holds back), `overlaps = True`: its `write`
    spends most of its time outside the GIL (a video encoder), so that writing it on a background
    thread overlaps the simulation (`RunRecorder`), and `uses_radar_jpeg = True`: it reads
    `Capture.radar_jpeg`, which the recorder then makes beside the simulation with the picture.
    """

    def write(self, capture: Capture) -> None:
        """Record one capture."""

    def close(self) -> None:
        """Finish the output."""


def _flush_sink(sink: Sink) -> None:
    """A sink's own `flush()` (optional: send what it holds back to its output), if it has one."""
    flush = getattr(sink, "flush", None)
    if callable(flush):
        flush()


def _latest(sensor: Any) -> Any:
    try:
        return sensor.data
    except Exception:  # noqa: BLE001 - a sensor without data yet records nothing
        return None


def _is_image(capture: Any) -> bool:
    return any(getattr(capture, k, None) is not None for k in ("rgb", "depth_planar", "ids"))


_DATA_TYPES: list[Any] = []


def _data_types() -> list[Any]:
    """The sensor data classes `sensor_data` sorts by: LidarData, RadarData, ImuData, CameraCaptures.

    Imported at the first call (not with this module) and kept.
    """
    if not _DATA_TYPES:
        from asvsim.sensors.camera.data import CameraCaptures
        from asvsim.sensors.imu.data import ImuData
        from asvsim.sensors.lidar.data import LidarData
        from asvsim.sensors.radar.data import RadarData

        _DATA_TYPES[:] = [LidarData, RadarData, ImuData, CameraCaptures]
    return _DATA_TYPES


def sensor_data(sim: Any, ego: str) -> dict[str, Any]:
    """The latest data of the ego's attached sensors by kind: lidar, radar, cameras, gnss, imu.

    cameras: name -> `CameraData` of every camera capture with an RGB, depth or segmentation image.
    """
    LidarData, RadarData, ImuData, CameraCaptures = _data_types()  # noqa: N806 - classes
    out: dict[str, Any] = {"lidar": None, "radar": None, "cameras": {}, "gnss": None, "imu": None}
    for sensor in sim.sensors(ego).values():
        data = _latest(sensor)
        if data is None:
            continue
        if isinstance(data, LidarData):
            out["lidar"] = out["lidar"] or data
        elif isinstance(data, RadarData):
            out["radar"] = out["radar"] or data
        elif isinstance(data, ImuData):
            out["imu"] = out["imu"] or data
        elif isinstance(data, CameraCaptures):
            out["cameras"].update({c.camera_name: c for c in data.captures if _is_image(c)})
        elif isinstance(data, Mapping):
            out["cameras"].update({k: v for k, v in data.items() if _is_image(v)})
        elif hasattr(data, "latitude_deg") and out["gnss"] is None:
            out["gnss"] = data
    return out


class _Writer:
    """Hands captures to the sinks on one background thread, in order.

    Captures go over in groups of `batch` (the last group at `close`): waking the writer thread
    costs the recording thread tens of microseconds, so it is woken once per group, not per
    sample. At most `depth` captures wait or are being written: a slow sink makes `put` wait
    (polling every `WAIT_S`) instead of holding captures without end. The counts of captures
    handed over and written are plain integers, each written by one thread only. A sink's
    exception is raised again in the recording thread by a later `put` or by `close`.
    """

    #: Poll period of a `put` waiting for the writer, s.
    WAIT_S = 0.0005

    def __init__(self, sinks: Sequence[Sink], depth: int = 8, batch: int = 4) -> None:
        self.sinks = list(sinks)
        self.depth = max(1, int(depth))
        self.batch = max(1, min(int(batch), self.depth))
        self._queue: queue.SimpleQueue[list[Capture] | None] = queue.SimpleQueue()
        self._group: list[Capture] = []
        self._sent = 0  # written by the recording thread only
        self._done = 0  # written by the writer thread only
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="asvsim-recorder", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while True:
            group = self._queue.get()
            if group is None:
                return
            for cap in group:
                self._write(cap)
                self._done += 1

    def _write(self, cap: Capture) -> None:
        if self._error is not None:
            return  # drain after a failure
        try:
            for sink in self.sinks:
                sink.write(cap)
        except BaseException as exc:  # noqa: BLE001 - re-raised in the recording thread
            self._error = exc

    def _raise(self) -> None:
        if self._error is not None:
            raise self._error

    def put(self, cap: Capture) -> None:
        """Queue one capture (waits while `depth` are queued or being written)."""
        self._raise()
        while self._sent - self._done >= self.depth and self._thread.is_alive():
            time.sleep(self.WAIT_S)
        self._sent += 1
        self._group.append(cap)
        if len(self._group) >= self.batch:
            self._hand_over()

    def _hand_over(self) -> None:
        """Queue the group being filled (if any) for the writer thread."""
        if self._group:
            self._queue.put(self._group)
            self._group = []

    def flush(self) -> None:
        """Wait until every capture handed over so far is written (the thread stays up)."""
        self._hand_over()
        while self._done < self._sent and self._thread.is_alive():
            time.sleep(self.WAIT_S)
        self._raise()

    def close(self) -> None:
        """Write what is queued, stop the thread, close the sinks."""
        self._hand_over()
        self._queue.put(None)
        self._thread.join()
        for sink in self.sinks:
            sink.close()
        self._raise()


class RunRecorder:
    """Samples `sim` every 1 / rate_hz simulated seconds into `sinks`.

    Sinks whose work is mostly outside the GIL (`overlaps = True`: the video sink, whose encoder
    releases it) write on a background thread, so that encoding overlaps the simulation; the
    others (MCAP, Rerun: Python building messages) write on the recording thread, where they cost
    less: on a background thread they take the GIL from the simulation in turns, and every hand-over
    costs more than the overlap gains (measured: `asvsim bench recording`, sinks `*_fg`). Those get
    the captures in groups of `INLINE_BATCH` (so `flush` or `close` finishes the last ones). Either
    way a sink sees the captures in order (handed over in groups) and produces the same bytes.

    Args:
        sim: the simulator (read only).
        sinks: where the captures go (closed by `close`).
        ego: the vessel described (default: the first).
        rate_hz: samples per simulated second, 1 to 120.
        waypoints_n: (W, 2) waypoints to draw (default: the simulator's goal, if any).
        background: True: every sink writes on a background thread; False: every sink on the
            recording thread; None (default): the sinks with `overlaps = True` on a background thread.
    """

    def __init__(
        self,
        sim: Any,
        sinks: Sequence[Sink],
        *,
        ego: str | None = None,
        rate_hz: float = 10.0,
        waypoints_n: np.ndarray | None = None,
        background: bool | None = None,
    ) -> None:
        self.sim = sim
        self.ego = ego if ego is not None else sim.vessel_names[0]
        if self.ego not in sim.vessel_names:
            raise ValueError(f"recording ego {self.ego!r} is not a vessel; vessels: {list(sim.vessel_names)}")
        self.period_s = 1.0 / check_fps(rate_hz)
        self.sinks = list(sinks)
        self.waypoints_n = waypoints_n
        self.captures = 0
        self._trail = np.zeros((2 * TRAIL_FRAMES, 2))
        self._trail_n = 0
        self._next_s = float(sim.time_s)
        self._collided = False
        self._pending: list[str] = []
        self.waypoint_radius_m = max(5.0, float(sim.vessel_params(self.ego).length_m))
        self._waypoint = 0
        if background is not None and not isinstance(background, bool):
            raise ValueError(f"recording background: must be True, False or None, got {background!r}")

        def threaded(sink: Sink) -> bool:
            return bool(background) if background is not None else bool(getattr(sink, "overlaps", False))

        behind = [sink for sink in self.sinks if threaded(sink)]
        self._inline = [sink for sink in self.sinks if not threaded(sink)]
        self._held: list[Capture] = []  # captures not yet written to the inline sinks
        # A new radar picture (about once per antenna turn) is made beside the simulation.
        self._pictures: ThreadPoolExecutor | None = None
        self._radar_seen: tuple[Any, Future[tuple[np.ndarray, bytes | None]] | None] = (None, None)
        self._radar_jpeg = any(getattr(sink, "uses_radar_jpeg", False) for sink in self.sinks)
        self._writer = _Writer(behind) if behind else None
        self._sampler = FrameSampler(sim, self.ego)

    def steps_to_next_frame(self) -> int:
        """Physics steps until the next sample is due (at least 1)."""
        left = self._next_s - float(self.sim.time_s)
        return max(1, int(math.ceil(left / float(self.sim.physics_dt) - 1e-9)))

    def event(self, text: str) -> None:
        """Note an event (goes with the next sample, at its time)."""
        self._pending.append(str(text))

    def _trail_add(self, x: float, y: float) -> np.ndarray:
        """Add (x_n, y_n) to the trail; the last `TRAIL_FRAMES` points (T, 2), m, as a read-only view.

        Rows once written are never written again: a full buffer is replaced by a new one (the
        frames keep their views of the old), so no copy per sample is needed.
        """
        if self._trail_n == len(self._trail):
            fresh = np.zeros_like(self._trail)
            fresh[:TRAIL_FRAMES] = self._trail[len(self._trail) - TRAIL_FRAMES :]
            self._trail, self._trail_n = fresh, TRAIL_FRAMES
        n = self._trail_n
        self._trail[n, 0], self._trail[n, 1] = x, y
        self._trail_n = n + 1
        view = self._trail[max(0, n + 1 - TRAIL_FRAMES) : n + 1]
        view.flags.writeable = False
        return view

    def _waypoint_events(self, eta: np.ndarray, values: dict[str, float]) -> list[str]:
        """Events 'waypoint k reached', for each waypoint (in order) now within `waypoint_radius_m`.

        The cross-track error to the leg being sailed goes into `values` (m, + to starboard of the leg).
        """
        wp = self.waypoints_n
        if wp is None or len(wp) == 0:
            return []
        wp = np.asarray(wp, float).reshape(-1, 2)
        out = []
        while self._waypoint < len(wp) and math.hypot(*(wp[self._waypoint] - eta[:2])) < self.waypoint_radius_m:
            out.append(f"waypoint {self._waypoint} reached")
            self._waypoint += 1
        k = min(max(self._waypoint, 1), len(wp) - 1)
        if len(wp) >= 2 and "cross_track_m" not in values:
            a, b = wp[k - 1], wp[k]
            d = b - a
            n = math.hypot(d[0], d[1])
            if n > 0:
                values["cross_track_m"] = float((d[0] * (eta[1] - a[1]) - d[1] * (eta[0] - a[0])) / n)
        return out

    def capture(
        self,
        *,
        plan_n: np.ndarray | None = None,
        notes: Mapping[str, str] | None = None,
        values: Mapping[str, float] | None = None,
    ) -> bool:
        """Record a sample if one is due; returns True if it did.

        Args:
            plan_n: the planner's chosen trajectory (K, 2), world NED, m.
            notes: extra HUD lines.
            values: named scalars to plot (for example the planner's "v_mps", "omega_radps", "cost").
        """
        t = float(self.sim.time_s)
        if t + 1e-9 < self._next_s:
            return False
        data = sensor_data(self.sim, self.ego)
        first_rgb = next((c.rgb for c in data["cameras"].values() if c.rgb is not None), None)
        frame = self._sampler.frame(waypoints_n=self.waypoints_n, plan_n=plan_n, radar=data["radar"],
                                    camera_rgb=first_rgb, notes=notes, trail=self._trail_add)  # fmt: skip
        eta = frame.ego_eta_n
        series = {str(k): float(v) for k, v in (values or {}).items()}
        events = self._pending + self._waypoint_events(eta, series)
        self._pending = []
        if frame.collided and not self._collided:
            events.append(f"collision of {self.ego} with {self.sim.collision_info(self.ego).object_name}")
        self._collided = frame.collided
        cap = Capture(frame, data["lidar"], data["radar"], data["cameras"], data["gnss"], tuple(events),
                      data["imu"], series, self._radar_products(data["radar"], frame.radar_image))  # fmt: skip
        if self._writer is not None:
            self._writer.put(cap)
        if self._inline:
            self._held.append(cap)
            if len(self._held) >= INLINE_BATCH:
                self._write_held()
        self.captures += 1
        while self._next_s <= t + 1e-9:
            self._next_s += self.period_s
        return True

    def _radar_products(
        self, radar: Any, image: np.ndarray | None
    ) -> Future[tuple[np.ndarray, bytes | None]] | None:
        """The picture thread's (picture, JPEG) of this radar data (started when the data is new)."""
        if radar is None or image is None:
            return None
        last, future = self._radar_seen
        if radar is last and future is not None:
            return future
        if self._pictures is None:
            self._pictures = ThreadPoolExecutor(max_workers=1, thread_name_prefix="asvsim-radar-picture")
        future = self._pictures.submit(radar_products, image, self._radar_jpeg)
        self._radar_seen = (radar, future)
        return future

    def _write_held(self) -> None:
        """Write the held captures to the sinks on this thread, in order."""
        held, self._held = self._held, []
        for sink in self._inline:
            for cap in held:
                sink.write(cap)

    def flush(self, sinks: bool = True) -> None:
        """Write every capture taken so far and have each sink send what it holds back.

        Waits for the writing thread; the recording goes on (`capture` may follow). A sink's
        `flush` is optional: MCAP writes its open chunk, Rerun sends its batched rows and waits for
        its own threads. `sinks=False`: only wait until the sinks' `write` calls are done (their
        libraries' own threads may still be at work).
        """
        if self._writer is not None:
            self._writer.flush()
        self._write_held()
        if sinks:
            for sink in self.sinks:
                _flush_sink(sink)

    def close(self) -> None:
        """Finish writing and close every sink."""
        writer, self._writer = self._writer, None
        try:
            if writer is not None:
                writer.close()
        finally:  # the files of the sinks on this thread are finished even if a threaded sink failed
            try:
                self._write_held()
            finally:
                inline, self._inline = self._inline, []
                for sink in inline:
                    sink.close()
                if self._pictures is not None:
                    self._pictures.shutdown(wait=True)
                    self._pictures = None


class VideoSink:
    """Draws each capture's composite into an MP4.

    The video plays at `fps`: real time when that equals the recorder's rate.

    Args:
        scene: the world.
        path: the .mp4 file.
        fps: video frame rate, 1 to 120.
        size: picture (width, height), px.
        view: map view, "scene" or "follow".
        detail_span_m: side of the detail map around the ego, m.
        png_dir: also write PNG frames there.
    """

    def __init__(
        self,
        scene: Scene,
        path: str | os.PathLike,
        *,
        fps: float = 10.0,
        size: tuple[int, int] = (1280, 720),
        view: View = "scene",
        detail_span_m: float = 120.0,
        png_dir: str | os.PathLike | None = None,
    ) -> None:
        self.overlaps = True  # the encoder (PyAV) releases the GIL: written on a background thread
        self.compositor = Compositor(scene, size, view=view, detail_span_m=detail_span_m)
        self.writer = VideoWriter(path, fps, size, png_dir=png_dir)

    @property
    def frames(self) -> int:
        """Frames written so far."""
        return self.writer.frames

    def write(self, capture: Capture) -> None:
        """Append the capture's composite."""
        self.writer.write(self.compositor.compose(capture.picture))

    def close(self) -> None:
        """Finish the video file."""
        self.writer.close()


class SimVideoRecorder(RunRecorder):
    """A `RunRecorder` with one `VideoSink`: the composite of `sim` every 1 / fps simulated s.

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
        name = ego if ego is not None else sim.vessel_names[0]
        if name not in sim.vessel_names:
            raise ValueError(f"recording ego {name!r} is not a vessel; vessels: {list(sim.vessel_names)}")
        length = float(sim.vessel_params(name).length_m)
        self.video = VideoSink(
            sim.scene, path, fps=fps, size=size, view=view, detail_span_m=detail_span_m(length), png_dir=png_dir
        )
        super().__init__(sim, [self.video], ego=ego, rate_hz=fps, waypoints_n=waypoints_n)

    @property
    def frames(self) -> int:
        """Frames written so far."""
        return self.video.frames
