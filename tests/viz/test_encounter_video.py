"""`asvsim encounters run SUITE:CASE --video`: an MP4 with one frame per plan period, the own ship where it is."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import av
import numpy as np
import pytest

from asvsim.encounters.harness import EncounterRunConfig, run_case
from asvsim.encounters.suites import get_case
from asvsim.encounters.world import case_scene
from asvsim.vessels import get_vessel
from asvsim.viz import palette
from asvsim.viz.encounter_video import EncounterVideo, target_colour


def _frames(path: Path) -> list[np.ndarray]:
    with av.open(str(path)) as c:
        return [f.to_ndarray(format="rgb24") for f in c.decode(c.streams.video[0])]


def _pixel(case, size_px: int, x_n: float, y_n: float) -> tuple[int, int]:
    """(row, col) of a world point on the scene map, from the water box (an open-water scene: no objects)."""
    water = np.asarray(case_scene(case).water_n, float)
    lo, hi = water.min(axis=0), water.max(axis=0)
    centre, side = 0.5 * (lo + hi), float(max(hi - lo)) + 20.0  # TopDownMap's default 10 m margin each side
    scale = size_px / side
    return int(round(size_px / 2 - (x_n - centre[0]) * scale)), int(round(size_px / 2 + (y_n - centre[1]) * scale))


def _near(picture: np.ndarray, rc: tuple[int, int], colour, radius: int = 2, tol: int = 45) -> bool:
    r, c = rc
    patch = picture[r - radius : r + radius + 1, c - radius : c + radius + 1].reshape(-1, 3).astype(int)
    return bool(np.any(np.abs(patch - np.asarray(colour)).max(axis=1) <= tol))


def _expected_frames(duration_s: float) -> int:
    """1 (the start) + one per plan period sailed."""
    cfg = EncounterRunConfig.for_length(float(get_vessel("mariner").length_m))
    steps = max(1, int(round(cfg.control_period_s / cfg.physics_dt_s)))
    control_dt = steps * cfg.physics_dt_s
    plan_every = max(1, int(round(cfg.plan_period_s / control_dt)))
    return 1 + math.ceil(round(duration_s / control_dt) / plan_every)


@pytest.mark.slow
def test_cli_video_decodes_with_one_frame_per_plan_period_and_the_own_ship_in_its_colour(tmp_path: Path):
    path = tmp_path / "imazu1.mp4"
    out = subprocess.run([sys.executable, "-m", "asvsim.cli.main", "encounters", "run", "imazu:1", "--planner", "none",
                          "--json", "--video", str(path), "--fps", "12", "--size", "640x360"],
                         capture_output=True, text=True, timeout=600, check=True)  # fmt: skip
    res = json.loads(out.stdout.strip().splitlines()[-1])
    frames = _frames(path)
    assert len(frames) == _expected_frames(res["duration_s"])
    assert frames[0].shape == (360, 640, 3)
    with av.open(str(path)) as c:
        assert float(c.streams.video[0].average_rate) == pytest.approx(12.0)
    case = get_case("imazu:1")
    own = _pixel(case, 360, case.own.x_n, case.own.y_n)
    tgt = _pixel(case, 360, case.targets[0].x_n, case.targets[0].y_n)
    first = frames[0]
    assert _near(first, own, palette.EGO)
    assert _near(first, tgt, target_colour(0)) and not _near(first, tgt, palette.EGO)
    # halfway between them, off the route: open water
    mid = ((own[0] + tgt[0]) // 2, (own[1] + tgt[1]) // 2 + 15)
    assert _near(first, mid, palette.WATER, tol=20) and not _near(first, mid, palette.EGO)
    # the last frame: the own ship at its final position (it sailed straight to the goal)
    last = frames[-1]
    assert _near(last, _pixel(case, 360, *case.goal_n), palette.EGO, radius=8)
    assert not _near(last, own, palette.EGO)


def test_encounter_video_frames_carry_the_hud_and_the_detail_map(tmp_path: Path):
    case = get_case("imazu:5")
    pictures = []

    class Keep(EncounterVideo):
        def capture(self, ep):
            pictures.append(self.compose(ep))
            super().capture(ep)

    video: list[Keep] = []

    def observer(ep):
        if not video:
            video.append(Keep(ep.core.worlds[ep.world].scene, tmp_path / "v.mp4", size=(1280, 720),
                              own_length_m=ep.length))
        if len(pictures) < 3:
            video[0].capture(ep)

    run_case(case, "none", 0, observer=observer, config=EncounterRunConfig.for_length(
        float(get_vessel("mariner").length_m), duration_factor=0.05))
    video[0].close()
    assert video[0].frames == 3 == len(_frames(tmp_path / "v.mp4"))
    pic = pictures[0]
    assert pic.shape == (720, 1280, 3)
    # the detail map (a 370 px square centred in the right-hand column) is water around the own ship
    col0 = 720 + (560 - 370) // 2
    assert _near(pic, (185, col0 + 185), palette.EGO, radius=3, tol=0)
    assert _near(pic, (20, col0 + 300), palette.WATER, radius=0, tol=0)
    # the HUD below it: text on the panel colour
    hud = pic[380:, 720:].reshape(-1, 3)
    assert np.mean(np.all(hud == palette.PANEL, axis=1)) > 0.5 and np.any(hud.max(axis=1) > 200)
    with pytest.raises(ValueError, match="width"):
        EncounterVideo(case_scene(case), tmp_path / "bad.mp4", size=(641, 360))


def test_cli_video_options_are_checked_before_the_run(tmp_path: Path):
    for args, msg in ((["--fps", "0"], "--fps"), (["--size", "641x360"], "--size"),
                      (["--size", "big"], "--size"), ([], "--video")):  # fmt: skip
        video = str(tmp_path) if msg == "--video" else str(tmp_path / "v.mp4")  # a folder is no video file
        out = subprocess.run([sys.executable, "-m", "asvsim.cli.main", "encounters", "run", "imazu:1", "--planner",
                              "none", "--video", video, *args], capture_output=True, text=True, timeout=120)
        assert out.returncode == 2 and msg in out.stderr, out.stderr
        assert not (tmp_path / "v.mp4").exists()
    out = subprocess.run([sys.executable, "-m", "asvsim.cli.main", "encounters", "run", "imazu", "--video",
                          str(tmp_path / "v.mp4")], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and "name one case" in out.stderr
