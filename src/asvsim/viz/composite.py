"""The composite picture of one frame: map and HUD, camera, detail map and radar PPI.

Layout for a W x H picture: the map is an H x H square at the left. The HUD (time, speed over
ground, heading, commands) goes into the right-hand column where the panels leave room for it,
else into the map's top-left corner. When the remaining column is at least 160 px
wide it holds the camera image (top, when there is one) and, below it, a detail map that follows
the ego (`detail_span_m` wide) and the radar PPI (when there is one), side by side or stacked,
whichever makes them larger. Narrower pictures are the map and the HUD alone.
"""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw

from asvsim.viz import palette
from asvsim.viz.frame import FrameInputs
from asvsim.viz.panels import fit, font, hud_lines, radar_panel
from asvsim.viz.topdown import TopDownMap, View
from asvsim.world.scene import Scene

#: Narrowest right-hand column that gets panels, px.
MIN_COLUMN_PX = 160


def check_size(size: tuple[int, int]) -> tuple[int, int]:
    """A picture size (width, height) in px: even numbers (H.264 needs them) in [64, 4096]."""
    w, h = size
    for name, v in (("width", w), ("height", h)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or not 64 <= v <= 4096 or v % 2:
            raise ValueError(f"video {name} must be an even integer in [64, 4096] px, got {v!r}")
    return int(w), int(h)


class Compositor:
    """Draws `FrameInputs` into W x H RGB pictures of one scene.

    Args:
        scene: the world (its map is drawn once).
        size: (width, height) in px.
        view: main map view, "scene" or "follow".
        follow_span_m: side of the main map in the follow view, m.
        detail_span_m: side of the detail map around the ego, m.
    """

    def __init__(
        self,
        scene: Scene,
        size: tuple[int, int] = (1280, 720),
        *,
        view: View = "scene",
        follow_span_m: float = 200.0,
        detail_span_m: float = 120.0,
    ) -> None:
        self.width, self.height = check_size(size)
        side = min(self.width, self.height)
        self.map = TopDownMap(scene, side, view=view, follow_span_m=follow_span_m)
        self.column = self.width - side
        self.scene = scene
        self.detail_span_m = float(detail_span_m)
        self._detail: dict[int, TopDownMap] = {}

    def _detail_map(self, side: int) -> TopDownMap:
        if side not in self._detail:
            self._detail[side] = TopDownMap(self.scene, side, view="follow", follow_span_m=self.detail_span_m)
        return self._detail[side]

    def compose(self, frame: FrameInputs) -> np.ndarray:
        """The picture: (height, width, 3) uint8 RGB, top row first."""
        canvas = np.empty((self.height, self.width, 3), np.uint8)
        canvas[:] = palette.PANEL
        side = self.map.size_px
        main = self.map.render_image(frame)
        x0, y = side, 0
        if self.column >= MIN_COLUMN_PX and frame.camera_rgb is not None:
            cam_h = min(self.height // 2, int(self.column * 0.75))
            canvas[:cam_h, x0:] = np.asarray(fit(frame.camera_rgb, self.column, cam_h))
            y = cam_h
        rest = self.height - y
        n = 2 if frame.radar_image is not None else 1
        beside, stacked = min(rest, self.column // n), min(self.column, rest // n)
        p = max(beside, stacked) if self.column >= MIN_COLUMN_PX else 0
        side_by_side = n == 1 or beside >= stacked
        used_w = p * n if side_by_side else p
        used_h = p if side_by_side else 2 * p
        hud_h = 10 + 20 * len(hud_lines(frame))
        if p and side_by_side and rest - used_h < hud_h and self.column - used_w < MIN_COLUMN_PX:
            if rest - hud_h >= 0.7 * p:  # smaller panels make room for the HUD below them
                p = used_h = rest - hud_h
                used_w = p * n
        if p and self.column - used_w >= MIN_COLUMN_PX:
            hud = Image.new("RGB", (self.column - used_w, rest), palette.PANEL)
            self._draw_hud(hud, frame)
            canvas[y:, x0 + used_w :] = np.asarray(hud)
        elif p and rest - used_h >= hud_h:
            hud = Image.new("RGB", (self.column, rest - used_h), palette.PANEL)
            self._draw_hud(hud, frame)
            canvas[y + used_h :, x0:] = np.asarray(hud)
        else:
            self._draw_hud(main, frame)
        canvas[:side, :side] = np.asarray(main)
        if p >= 32:
            p = int(p)
            detail = self._detail_map(p).render_image(frame)
            label = f"{self.detail_span_m:.0f} m around {frame.ego_name}"
            ImageDraw.Draw(detail).text((6, 4), label, fill=palette.TEXT, font=font(13))
            canvas[y : y + p, x0 : x0 + p] = np.asarray(detail)
            if n == 2:
                ry, rx = (y, x0 + p) if side_by_side else (y + p, x0)
                canvas[ry : ry + p, rx : rx + p] = np.asarray(radar_panel(frame.radar_image, p))
        return canvas

    @staticmethod
    def _draw_hud(canvas: Image.Image, frame: FrameInputs) -> None:
        lines = hud_lines(frame)
        draw = ImageDraw.Draw(canvas)
        f = font(15)
        width = 12 + max(int(draw.textlength(line, font=f)) for line in lines)
        if width > canvas.width:  # a narrow column: a smaller font
            f = font(12)
            width = 12 + max(int(draw.textlength(line, font=f)) for line in lines)
        draw.rectangle([0, 0, width, 10 + 20 * len(lines)], fill=palette.PANEL)
        for k, line in enumerate(lines):
            colour = (255, 80, 80) if line == "COLLISION" else palette.TEXT
            draw.text((6, 6 + 20 * k), line, fill=colour, font=f)
