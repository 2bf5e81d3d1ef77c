"""The viewer in a real browser (issue 14 §2): the page that `asvsim run --rerun-serve` serves on
127.0.0.1, opened in headless Chromium, shows the scene: the screenshot is not blank and its 3-D
view has the water, land and ego-vessel colours."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from browser import CHROMIUM, screenshot_when

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(CHROMIUM is None, reason="needs Debian's chromium (make install puts it there as root)"),
]

# 60 m x 60 m of water with a land block: small enough for the 5 m ego to be tens of pixels wide.
SCENE = """
name = "browser_test"
seed = 0
[world]
water = { box = [30.0, 30.0, 60.0, 60.0, 0.0] }
depth_m = 10.0
shore_margin_m = 15.0
[[world.objects]]
name = "island"
class = "land"
box = [45.0, 45.0, 12.0, 12.0, 0.0]
height_m = 2.0
[[vessels]]
name = "Ego"
type = "milliampere"
pose = [15.0, 15.0, 45.0]
"""


def water_like(px: np.ndarray) -> np.ndarray:
    """Blue-dominant pixels (the water, lit or not)."""
    r, g, b = (px[..., k].astype(int) for k in range(3))
    return (b > r + 40) & (b > g + 10)


def land_like(px: np.ndarray) -> np.ndarray:
    """Tan pixels of the land (red > green > blue, not saturated)."""
    r, g, b = (px[..., k].astype(int) for k in range(3))
    return (r > b + 20) & (g > b + 10) & (r - g < 40) & (b > 40)


def ego_like(px: np.ndarray) -> np.ndarray:
    """The ego's yellow (255, 214, 0), lit: strong red and green, little blue."""
    r, g, b = (px[..., k].astype(int) for k in range(3))
    return (r > 120) & (g > 90) & (b < 70) & (r - b > 100) & (np.abs(r - g) < 90)


def test_served_viewer_shows_the_scene_in_chromium(tmp_path: Path):
    scenario = tmp_path / "scene.toml"
    scenario.write_text(SCENE)
    cmd = [sys.executable, "-m", "asvsim.cli.main", "run", str(scenario), "--duration", "5", "--thrust", "0.7",
           "--rerun-serve", "--quiet"]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        url = None
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and url is None:
            line = proc.stdout.readline()
            if not line and proc.poll() is not None:
                break
            found = re.search(r"serving the recording at (http://127\.0\.0\.1:\d+/\S+)", line)
            url = found.group(1) if found else None
        assert url is not None, proc.stderr.read() if proc.poll() is not None else "no URL printed"

        def world_view(shot: np.ndarray) -> np.ndarray:
            h, w, _ = shot.shape
            return shot[int(0.1 * h) : int(0.6 * h), : int(0.6 * w)]

        def ready(shot: np.ndarray) -> bool:
            view = world_view(shot)
            return water_like(view).mean() > 0.01 and ego_like(view).sum() >= 20

        shot = screenshot_when(url, ready, timeout_s=240.0)
        assert shot.std() > 10.0, "the page is blank"
        view = world_view(shot)
        assert water_like(view).mean() > 0.01, "no water colour in the 3-D view"
        assert land_like(view).mean() > 0.005, "no land colour in the 3-D view"
        assert ego_like(view).sum() >= 20, "no ego-vessel colour in the 3-D view"
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=30)
