"""Videos of encounter runs (`asvsim encounters run SUITE:CASE --video out.mp4`).

One frame per plan period of the run (the harness's decision step: 5 s for a 50 m ship, x sqrt(L /
50 m)), played at `fps` frames per second: a time-lapse, since sea-going encounters last tens of
minutes. Each W x H frame:

- left, H x H: the whole case (north up, east right) with the own ship's route and goal, every ship as
  a symbol of its hull (drawn at least `MIN_SHIP_PX` long, so that ships stay visible over
  nautical miles) with its trail, and per target in its colour the predicted closest point of
  approach: x marks where the own ship and the target will be at TCPA, joined by a line (while TCPA > 0);
- right, when the column is at least `composite.MIN_COLUMN_PX` wide: the same around the own ship
  (`detail_span_m` wide, default 30 own ship lengths; when the column leaves `HUD_PX` below it),
  and below it the HUD: time, speed, heading,
  commands, per target its encounter classification (the own ship's role as the rule monitor
  classified it), range, CPA and TCPA, and the rule scores of the monitor's report so far.
  Narrower pictures carry the HUD in the map's corner.

`EncounterVideoObserver(path)` is the observer of `encounters.harness.run_case` that writes one.
The episode is read through `EncounterView` (what `asvsim.encounters.harness.EncounterEpisode`
has), never changed. Frames: world NED (x north, y east), metres; headings clockwise from north, rad.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np
from PIL import Image, ImageDraw

from asvsim.viz import palette
from asvsim.viz.composite import MIN_COLUMN_PX, check_size
from asvsim.viz.frame import FrameInputs
from asvsim.viz.panels import font, hud_lines
from asvsim.viz.topdown import MapTransform, TopDownMap
from asvsim.viz.video import VideoWriter
from asvsim.world.scene import Scene

#: Shortest drawn ship symbol, px (its beam at least a third of that).
MIN_SHIP_PX = 14.0
#: Height kept for the HUD below the detail map, px (a HUD of 3 targets and the rule scores).
HUD_PX = 350
#: Target colours, in the order of the case's targets (repeated beyond three).
TARGET_COLOURS: tuple[palette.RGB, ...] = ((235, 64, 64), (255, 150, 30), (190, 100, 240))


class EncounterView(Protocol):
    """What a frame reads from a running encounter episode (`EncounterEpisode` has it)."""

    core: Any  # `asvsim.sim.core.WorldCore`
    world: int
    names: list[str]
    live: dict[str, Any]
    route: list[np.ndarray]
    monitor: Any  # `asvsim.colreg.RuleMonitor` (its `report()`)
    length: float  # the own ship's length, m

    def tracks(self) -> tuple[Any, list[Any]]:
        """Own ship and targets as `ShipTrack`s."""
        ...


def target_colour(k: int) -> palette.RGB:
    """The colour of target k (0-based)."""
    return TARGET_COLOURS[k % len(TARGET_COLOURS)]


def _velocity(track: Any) -> np.ndarray:
    return float(track.sog) * np.array([math.cos(track.cog), math.sin(track.cog)])


class EncounterVideo:
    """An MP4 of an encounter run: call `capture(episode)` at the start and after every plan period.

    Args:
        scene: the case's world (`episode.core.worlds[episode.world].scene`).
        path: the .mp4 file. fps: video frames per second (1 to 120). size: (width, height), px.
        own_length_m: the own ship's length, m (sets the default detail span).
        detail_span_m: side of the map around the own ship, m (default 30 own ship lengths).
        png_dir: also write the frames as PNG files there.
        own_name: the own ship's vessel name in the core.
    """

    def __init__(self, scene: Scene, path: str | os.PathLike, *, fps: float = 10.0, size: tuple[int, int] = (1280, 720),
                 own_length_m: float = 50.0, detail_span_m: float | None = None,
                 png_dir: str | os.PathLike | None = None, own_name: str = "own") -> None:  # fmt: skip
        self.width, self.height = check_size(size)
        if not (math.isfinite(own_length_m) and own_length_m > 0):
            raise ValueError(f"own_length_m: must be > 0 m, got {own_length_m!r}")
        span = 30.0 * own_length_m if detail_span_m is None else float(detail_span_m)
        side = min(self.width, self.height)
        self.map = TopDownMap(scene, side, view="scene")
        self.column = self.width - side
        self.detail_px = min(self.column, self.height - HUD_PX) if self.column >= MIN_COLUMN_PX else 0
        self.detail = (TopDownMap(scene, self.detail_px, view="follow", follow_span_m=span)
                       if self.detail_px >= 32 else None)  # fmt: skip
        self.own_name = own_name
        self.trails: dict[str, list[tuple[float, float]]] = {}
        self.writer = VideoWriter(path, fps, (self.width, self.height), png_dir=png_dir)
        self.last: FrameInputs | None = None

    @property
    def frames(self) -> int:
        """Frames written so far."""
        return self.writer.frames

    # ------------------------------------------------------------------ frame inputs
    def frame_inputs(self, ep: EncounterView) -> FrameInputs:
        """The `FrameInputs` of the episode now (the own ship as the ego, its route as waypoints)."""
        core, b = ep.core, ep.world
        s = core.slot(b, 0)
        own, targets = ep.tracks()
        for name, tr in ((self.own_name, own), *zip(ep.names, targets, strict=True)):
            self.trails.setdefault(name, []).append((float(tr.x_n), float(tr.y_n)))
        rel = float(own.cog) - float(own.psi)
        nu = np.array([own.sog * math.cos(rel), own.sog * math.sin(rel), float(core.x[s, 5])])
        K = core.vessel(s).dyn.n_thrusters
        cmds = tuple((float(t), float(a)) for t, a in zip(core.thrust[s, :K], core.angle[s, :K], strict=True))
        return FrameInputs(
            time_s=core.time_s(b), ego_name=self.own_name, ego_eta_n=np.array([own.x_n, own.y_n, own.psi], float),
            ego_nu_b=nu, hulls=tuple(core.dynamic_objects(b)), commands=cmds,
            trail_n=np.asarray(self.trails[self.own_name], float), waypoints_n=np.vstack(ep.route),
            collided=bool(core.info[s].has_collided),
        )  # fmt: skip

    # ------------------------------------------------------------------ drawing
    def _draw_overlays(self, img: Image.Image, tf: MapTransform, frame: FrameInputs, ep: EncounterView) -> None:
        draw = ImageDraw.Draw(img)
        own, targets = ep.tracks()
        for k, (name, tr) in enumerate(zip(ep.names, targets, strict=True)):
            colour = target_colour(k)
            trail = self.trails.get(name, [])
            if len(trail) > 1:
                draw.line([tuple(p) for p in tf(np.asarray(trail)).tolist()], fill=colour, width=1)
            live = ep.live.get(name, {})
            tcpa = float(live.get("tcpa_s", 0.0))
            if tcpa > 0.0:
                p_own = np.array([own.x_n, own.y_n]) + _velocity(own) * tcpa
                p_tgt = np.array([tr.x_n, tr.y_n]) + _velocity(tr) * tcpa
                a, c = tf(np.vstack([p_own, p_tgt]))
                draw.line([tuple(a), tuple(c)], fill=colour, width=1)
                for q in (a, c):
                    draw.line([(q[0] - 5, q[1] - 5), (q[0] + 5, q[1] + 5)], fill=colour, width=2)
                    draw.line([(q[0] - 5, q[1] + 5), (q[0] + 5, q[1] - 5)], fill=colour, width=2)
        for h in frame.hulls:
            if h.name == frame.ego_name:
                continue
            k = ep.names.index(h.name) if h.name in ep.names else 0
            self._ship(draw, tf, h.footprint_n, target_colour(k))
            c = tf(np.asarray(h.footprint_n, float).mean(axis=0)[None])[0]
            draw.text((c[0] + 9, c[1] - 16), h.name.replace("target_", "T"), fill=palette.TEXT, font=font(12))
        own_hull = next(h for h in frame.hulls if h.name == frame.ego_name)
        self._ship(draw, tf, own_hull.footprint_n, palette.EGO)

    @staticmethod
    def _ship(draw: ImageDraw.ImageDraw, tf: MapTransform, footprint_n: np.ndarray, colour: palette.RGB) -> None:
        """A hull as a symbol at least MIN_SHIP_PX long (its outline scaled about its centre, bow kept)."""
        fp = np.asarray(footprint_n, float)
        if len(fp) < 3:
            return
        centre = 0.5 * (fp.max(axis=0) + fp.min(axis=0))
        d = fp - centre
        _u, _s, vt = np.linalg.svd(d, full_matrices=False)  # the outline's long and short axes
        along = d @ vt[0]
        across = d @ vt[1]
        length = float(np.ptp(along)) * tf.scale
        beam = float(np.ptp(across)) * tf.scale
        ka = max(1.0, MIN_SHIP_PX / max(length, 1e-9))
        kb = max(1.0, MIN_SHIP_PX / 3.0 / max(beam, 1e-9))
        pts = centre + np.outer(along * ka, vt[0]) + np.outer(across * kb, vt[1])
        draw.polygon([tuple(p) for p in tf(pts).tolist()], fill=colour, outline=palette.OUTLINE)

    def _hud(self, frame: FrameInputs, ep: EncounterView) -> list[str]:
        lines = hud_lines(frame)
        for name in ep.names:
            live = ep.live.get(name, {})
            if not live:
                continue
            rng, cpa, tcpa = (float(live.get(k, math.nan)) for k in ("range_m", "cpa_m", "tcpa_s"))
            lines.append(f"{name.replace('target_', 'T')} {live.get('encounter', 'SAFE'):<18} "
                         f"r {rng / 1000:5.2f} km")  # fmt: skip
            lines.append(f"    CPA {cpa / 1000:5.2f} km  TCPA {tcpa:6.0f} s")
        rep = ep.monitor.report()
        scores: Mapping[str, float] = rep.get("rule_scores", {})
        if scores:
            items = [f"{k.removeprefix('rule_')}: {v:.2f}" for k, v in scores.items()]
            lines.append("rule scores so far")
            lines += ["  " + "  ".join(items[j : j + 4]) for j in range(0, len(items), 4)]
        flags = [f for f, on in (("COLLISION", rep.get("collision")), ("near miss", rep.get("near_miss"))) if on]
        if flags:
            lines.append(" ".join(flags))
        return lines

    @staticmethod
    def _draw_text(img: Image.Image, lines: Sequence[str], x: int, y: int) -> None:
        draw = ImageDraw.Draw(img)
        f = font(15 if img.width - x >= 330 else 12)
        step = 20 if f.size >= 15 else 16  # type: ignore[union-attr]
        width = 12 + max(int(draw.textlength(line, font=f)) for line in lines)
        draw.rectangle([x, y, x + width, y + 10 + step * len(lines)], fill=palette.PANEL)
        for k, line in enumerate(lines):
            colour = (255, 80, 80) if line.startswith("COLLISION") else palette.TEXT
            draw.text((x + 6, y + 6 + step * k), line, fill=colour, font=f)

    def compose(self, ep: EncounterView) -> np.ndarray:
        """The picture of the episode now: (height, width, 3) uint8 RGB (also adds to the trails)."""
        frame = self.frame_inputs(ep)
        self.last = frame
        canvas = Image.new("RGB", (self.width, self.height), palette.PANEL)
        main = self.map.render_image(frame)
        self._draw_overlays(main, self.map.transform(frame), frame, ep)
        canvas.paste(main, (0, 0))
        side = self.map.size_px
        lines = self._hud(frame, ep)
        if self.detail is not None:
            detail = self.detail.render_image(frame)
            self._draw_overlays(detail, self.detail.transform(frame), frame, ep)
            label = f"{self.detail.follow_span_m / 1000:.1f} km around {frame.ego_name}"
            ImageDraw.Draw(detail).text((6, 4), label, fill=palette.TEXT, font=font(13))
            canvas.paste(detail, (side + (self.column - self.detail_px) // 2, 0))
            self._draw_text(canvas, lines, side, self.detail_px)
        elif self.column >= MIN_COLUMN_PX:
            self._draw_text(canvas, lines, side, 0)
        else:
            self._draw_text(canvas, lines, 0, 0)
        return np.asarray(canvas)

    def capture(self, ep: EncounterView) -> None:
        """Draw and write one frame of the episode now."""
        self.writer.write(self.compose(ep))

    def close(self) -> None:
        """Finish the file."""
        self.writer.close()


class EncounterVideoObserver:
    """`run_case(..., observer=EncounterVideoObserver(path))`: an `EncounterVideo` of the run.

    The video opens on the first frame, in the episode's world; `close()` finishes the file.
    """

    def __init__(self, path: str | os.PathLike, *, fps: float = 10.0, size: tuple[int, int] = (1280, 720)) -> None:
        self.path, self.fps, self.size = path, fps, size
        self.video: EncounterVideo | None = None

    def __call__(self, ep: EncounterView) -> None:
        """Draw a frame of the episode now."""
        if self.video is None:
            self.video = EncounterVideo(ep.core.worlds[ep.world].scene, self.path, fps=self.fps, size=self.size,
                                        own_length_m=float(ep.length))  # fmt: skip
        self.video.capture(ep)

    def close(self) -> None:
        """Finish the file (if a frame was drawn)."""
        if self.video is not None:
            self.video.close()
