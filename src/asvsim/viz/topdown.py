"""The top-down map of a scene with the vessels and the ego's overlays.

Water, shores, quays, buildings, bridges and buoys, with the vessels, the ego's trail, heading and
velocity, waypoints, the planner's trajectory and the LiDAR returns.

North is up and east is right (world NED x up, y right). The static part is drawn once per view
and reused; each frame only adds what moves. Two views: `"scene"` fits the whole world in the
picture; `"follow"` keeps the ego in the centre of a square `follow_span_m` metres wide.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from PIL import Image, ImageDraw

from asvsim.viz import palette
from asvsim.viz.frame import FrameInputs
from asvsim.world.scene import Scene, SceneObject, SemanticClass

View = Literal["scene", "follow"]
#: Smallest drawn size of a buoy or vessel, px (so that they stay visible at any scale).
MIN_MARK_PX = 3.0
#: The velocity arrow shows where the ego will be in this many seconds.
VELOCITY_LOOKAHEAD_S = 10.0


class MapTransform:
    """World NED (x, y) metres -> picture pixels (column, row) for a square view.

    Args:
        centre_n: (x, y) world point at the picture's centre, m.
        metres: width (= height) of the view, m.
        size_px: picture width (= height), px.
    """

    def __init__(self, centre_n: tuple[float, float], metres: float, size_px: int) -> None:
        self.centre_n = (float(centre_n[0]), float(centre_n[1]))
        self.scale = size_px / float(metres)  # px per metre
        self.size_px = int(size_px)

    def __call__(self, xy_n: np.ndarray) -> np.ndarray:
        """(P, 2) world points -> (P, 2) float pixel coordinates (column, row)."""
        p = np.asarray(xy_n, float).reshape(-1, 2)
        half = 0.5 * self.size_px
        col = half + (p[:, 1] - self.centre_n[1]) * self.scale
        row = half - (p[:, 0] - self.centre_n[0]) * self.scale
        return np.stack([col, row], axis=1)


def _poly(draw: ImageDraw.ImageDraw, px: np.ndarray, fill: palette.RGB, outline: palette.RGB | None = None) -> None:
    if len(px) >= 3:
        draw.polygon([tuple(p) for p in px.tolist()], fill=fill, outline=outline)


def _scene_box(scene: Scene, margin_m: float) -> tuple[tuple[float, float], float]:
    """Centre and side (m) of a square around the water (and every object but the big land)."""
    water = np.asarray(scene.water_n, float)
    pts = [water] if len(water) else []
    for o in scene.objects:
        if len(o.footprint_n) and not o.holes_n:
            pts.append(np.asarray(o.footprint_n, float))
    allp = np.concatenate(pts) if pts else np.zeros((1, 2))
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    if len(water):
        wlo, whi = water.min(axis=0), water.max(axis=0)
        span = whi - wlo
        lo = np.maximum(lo, wlo - 0.25 * span)  # land masses reach far: keep the water in view
        hi = np.minimum(hi, whi + 0.25 * span)
    centre = 0.5 * (lo + hi)
    side = float(max(hi - lo)) + 2.0 * margin_m
    return (float(centre[0]), float(centre[1])), max(side, 1.0)


class TopDownMap:
    """Draws the map of a scene at `size_px` x `size_px`.

    Args:
        scene: the world.
        size_px: picture side, px (16 to 8192).
        view: "scene" (the whole world) or "follow" (centred on the ego).
        follow_span_m: side of the follow view, m.
        margin_m: free border around the world in the scene view, m.
    """

    def __init__(
        self,
        scene: Scene,
        size_px: int,
        *,
        view: View = "scene",
        follow_span_m: float = 200.0,
        margin_m: float = 10.0,
    ) -> None:
        if isinstance(size_px, bool) or not isinstance(size_px, int) or not 16 <= size_px <= 8192:
            raise ValueError(f"map size_px must be an integer in [16, 8192], got {size_px!r}")
        if view not in ("scene", "follow"):
            raise ValueError(f"map view must be 'scene' or 'follow', got {view!r}")
        if not (math.isfinite(follow_span_m) and 1.0 <= follow_span_m <= 1.0e5):
            raise ValueError(f"map follow_span_m must be in [1, 1e5] m, got {follow_span_m!r}")
        self.scene = scene
        self.size_px = size_px
        self.view: View = view
        self.follow_span_m = float(follow_span_m)
        # Objects with holes (a shore around a lake) first, so that what lies in the holes is drawn over.
        self._static = sorted(
            (o for o in scene.objects if len(o.footprint_n) >= 3), key=lambda o: (not o.holes_n, o.semantic == 8)
        )
        self._background: Image.Image | None = None
        if view == "scene":
            centre, side = _scene_box(scene, margin_m)
            self._scene_tf = MapTransform(centre, side, size_px)
            self._background = self._draw_static(self._scene_tf)

    def transform(self, frame: FrameInputs) -> MapTransform:
        """The world-to-pixel transform used for `frame`."""
        if self.view == "scene":
            return self._scene_tf
        x, y = float(frame.ego_eta_n[0]), float(frame.ego_eta_n[1])
        return MapTransform((x, y), self.follow_span_m, self.size_px)

    def _draw_static(self, tf: MapTransform) -> Image.Image:
        img = Image.new("RGB", (self.size_px, self.size_px), palette.SHORE)
        draw = ImageDraw.Draw(img)
        water = np.asarray(self.scene.water_n, float)
        if len(water) >= 3:
            _poly(draw, tf(water), palette.WATER)
        for o in self._static:
            colour = palette.class_colour(o.semantic)
            px = tf(o.footprint_n)
            if o.semantic == SemanticClass.BUOY:
                self._mark(draw, px, colour)
                continue
            _poly(draw, px, colour)
            for hole in o.holes_n:
                _poly(draw, tf(hole), palette.WATER)
        return img

    @staticmethod
    def _mark(draw: ImageDraw.ImageDraw, px: np.ndarray, colour: palette.RGB) -> None:
        """A polygon, or a disc of `MIN_MARK_PX` if the polygon is smaller than that."""
        lo, hi = px.min(axis=0), px.max(axis=0)
        if float(max(hi - lo)) >= MIN_MARK_PX:
            _poly(draw, px, colour, palette.OUTLINE)
        else:
            c = 0.5 * (lo + hi)
            r = MIN_MARK_PX
            draw.ellipse([c[0] - r, c[1] - r, c[0] + r, c[1] + r], fill=colour, outline=palette.OUTLINE)

    def render(self, frame: FrameInputs) -> np.ndarray:
        """The map of `frame`: (size_px, size_px, 3) uint8 RGB, top row first."""
        return np.asarray(self.render_image(frame))

    def render_image(self, frame: FrameInputs) -> Image.Image:
        """The map of `frame` as a Pillow RGB image (to draw more on it)."""
        tf = self.transform(frame)
        img = self._background.copy() if self._background is not None else self._draw_static(tf)
        draw = ImageDraw.Draw(img)
        if frame.waypoints_n is not None and len(frame.waypoints_n):
            wp = tf(frame.waypoints_n)
            if len(wp) > 1:
                draw.line([tuple(p) for p in wp.tolist()], fill=palette.WAYPOINT, width=1)
            for c in wp:
                draw.ellipse([c[0] - 4, c[1] - 4, c[0] + 4, c[1] + 4], outline=palette.WAYPOINT, width=2)
        if frame.trail_n is not None and len(frame.trail_n) > 1:
            draw.line([tuple(p) for p in tf(frame.trail_n).tolist()], fill=palette.TRAIL, width=1)
        if frame.plan_n is not None and len(frame.plan_n) > 1:
            draw.line([tuple(p) for p in tf(frame.plan_n).tolist()], fill=palette.PLAN, width=2)
        for h in frame.hulls:
            self._draw_hull(draw, tf, h, ego=h.name == frame.ego_name)
        self._draw_ego_vectors(draw, tf, frame)
        if frame.lidar_points_n is not None and len(frame.lidar_points_n):
            px = np.floor(tf(frame.lidar_points_n))
            inside = ((px >= 0) & (px < self.size_px - 1)).all(axis=1)
            px = px[inside]
            # Each return is a 2 x 2 px dot: the four corners as one point list.
            dots = np.concatenate([px, px + (1, 0), px + (0, 1), px + (1, 1)])
            draw.point(dots.ravel().tolist(), fill=palette.LIDAR)
        return img

    def _draw_hull(self, draw: ImageDraw.ImageDraw, tf: MapTransform, h: SceneObject, ego: bool) -> None:
        if len(h.footprint_n) < 3:
            return
        colour = palette.EGO if ego else palette.class_colour(h.semantic)
        self._mark(draw, tf(h.footprint_n), colour)

    def _draw_ego_vectors(self, draw: ImageDraw.ImageDraw, tf: MapTransform, frame: FrameInputs) -> None:
        x, y, psi = (float(v) for v in frame.ego_eta_n)
        c0 = tf(np.array([[x, y]]))[0]
        head_px = 30.0
        hx, hy = c0[0] + head_px * math.sin(psi), c0[1] - head_px * math.cos(psi)
        draw.line([tuple(c0), (hx, hy)], fill=palette.EGO, width=1)
        v = frame.velocity_n * VELOCITY_LOOKAHEAD_S
        if float(np.hypot(*v)) * tf.scale >= 2.0:
            tip = tf(np.array([[x + v[0], y + v[1]]]))[0]
            draw.line([tuple(c0), tuple(tip)], fill=palette.VELOCITY, width=2)
            ang = math.atan2(tip[1] - c0[1], tip[0] - c0[0])
            for side in (-1.0, 1.0):
                a = ang + math.pi + side * 0.45
                draw.line(
                    [tuple(tip), (tip[0] + 7 * math.cos(a), tip[1] + 7 * math.sin(a))], fill=palette.VELOCITY, width=2
                )
