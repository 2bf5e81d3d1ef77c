"""Datasets recorded along one simulated run (`--poses run`): continuous ego motion, traffic that keeps
its identity and moves consistently, velocities that match the poses, deterministic bytes whatever the
sharding, and resume after kills."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from render_check import needs_egl
from test_generate import KILLER, tree

from asvsim.datasets.generate import DatasetConfig, generate_dataset
from asvsim.datasets.run import MAX_YAW_RATE, RunTrack
from asvsim.datasets.scenarios import scenario_world

pytestmark = needs_egl

FRAMES = 12
DT = 0.5
SPEED = 2.0
ARGS = ["--scenario", "pcg:3:4", "--frames", str(FRAMES), "--seed", "5", "--width", "48", "--height", "36",
        "--traffic", "2", "--buoys", "4", "--poses", "run", "--frame-dt", str(DT), "--speed", str(SPEED)]  # fmt: skip


def cli(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "asvsim.cli.main", "dataset", *ARGS, "--out", str(out), "--quiet", *extra]


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("run")
    subprocess.run(cli(out), check=True, timeout=120)
    return out


def labels(root: Path) -> list[dict]:
    return [json.loads((root / "labels" / f"{k:06d}.json").read_text()) for k in range(FRAMES)]


def nav(root: Path) -> dict[str, np.ndarray]:
    lines = (root / "nav.csv").read_text().strip().split("\n")
    head = lines[0].split(",")
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return {h: rows[:, i] for i, h in enumerate(head)}


def test_ego_moves_continuously_and_frames_carry_the_sequence(reference: Path):
    labs = labels(reference)
    for k, lab in enumerate(labs):
        assert lab["sequence"]["run"] == 0 and lab["sequence"]["index"] == k
        assert lab["sequence"]["time_s"] == pytest.approx(k * DT) == lab["time_s"]
        assert lab["sequence"]["contact"] is False  # the ego's lane is clear of the traffic and the banks
    eta = np.array([lab["ego"]["eta_n"] for lab in labs])
    step = np.hypot(*np.diff(eta[:, :2], axis=0).T)
    # under way from the start: each frame about speed * dt further on
    assert np.all(step > 0.8 * SPEED * DT) and np.all(step < 1.2 * SPEED * DT)
    turn = np.abs(np.remainder(np.diff(eta[:, 2]) + math.pi, 2 * math.pi) - math.pi)
    assert np.all(turn <= 1.2 * MAX_YAW_RATE * DT)


def test_nav_velocities_match_the_pose_differences(reference: Path):
    n = nav(reference)
    c, s = np.cos(n["psi_rad"]), np.sin(n["psi_rad"])
    vel = np.c_[c * n["u_mps"] - s * n["v_mps"], s * n["u_mps"] + c * n["v_mps"]]
    fd = np.diff(np.c_[n["x_n"], n["y_n"]], axis=0) / DT
    # mean velocity over a frame interval (trapezoid of the two ends) = displacement / dt
    np.testing.assert_allclose(0.5 * (vel[1:] + vel[:-1]), fd, atol=0.03)
    dpsi = np.remainder(np.diff(n["psi_rad"]) + math.pi, 2 * math.pi) - math.pi
    np.testing.assert_allclose(0.5 * (n["r_radps"][1:] + n["r_radps"][:-1]), dpsi / DT, atol=0.01)
    np.testing.assert_allclose(n["gyro_z"], n["r_radps"], atol=1e-12)
    for lab in labels(reference):
        np.testing.assert_allclose(lab["nav"]["velocity_n"][:2], vel[lab["frame"]], atol=1e-12)


def test_traffic_keeps_its_ids_and_moves_consistently(reference: Path):
    labs = labels(reference)
    ids = [[(t["name"], t["sim_name"], t["instance_id"], t["seg_id"]) for t in lab["traffic"]] for lab in labs]
    assert len(ids[0]) == 2 and all(i == ids[0] for i in ids)
    rows = [line.split(",") for line in (reference / "segmentation_colormap_list.csv").read_text().split()[1:]]
    for name, _sim, _inst, seg in ids[0]:
        assert rows[seg][0] == name  # the colour-map row of the seg id is that vessel
    for j in range(2):
        p = np.array([lab["traffic"][j]["eta_n"] for lab in labs])
        v = np.array([lab["traffic"][j]["velocity_n"] for lab in labs])
        d = np.hypot(*np.diff(p[:, :2], axis=0).T)
        speed = labs[0]["traffic"][j]["speed_mps"]
        assert np.all(d <= speed * DT + 1e-9) and np.all(d > 0.5 * speed * DT)
        straight = np.abs(np.diff(p[:, 2])) < 1e-12  # no waypoint passed in the interval
        np.testing.assert_allclose(np.diff(p[:, :2], axis=0)[straight], v[:-1, :2][straight] * DT, atol=1e-9)
    seen = {b["name"]: b["seg_id"] for lab in labs for b in lab["boxes"] if b["name"].startswith("Vessel_")}
    assert all(seen[name] == seg for name, _sim, _inst, seg in ids[0] if name in seen)


def test_checkpoint_restore_repeats_the_run():
    sw = scenario_world("pcg:3:4")
    a = RunTrack(sw.scene, sw.path_n, "milliampere", 5, 2, SPEED, DT)
    late = a.state_at(70)
    back = a.state_at(35)  # restored from the frame-32 checkpoint, stepped on
    again = a.state_at(70)
    b = RunTrack(sw.scene, sw.path_n, "milliampere", 5, 2, SPEED, DT)
    fresh = b.state_at(35)
    assert np.array_equal(back.eta_n, fresh.eta_n) and np.array_equal(back.nu_b, fresh.nu_b)
    assert np.array_equal(late.eta_n, again.eta_n) and np.array_equal(late.a_b, again.a_b)
    assert [t.eta_n for t in back.traffic] == [t.eta_n for t in fresh.traffic]


def test_killed_runs_resume_to_identical_bytes_and_sharding_invariant(reference: Path, tmp_path: Path):
    sharded = tmp_path / "sharded"
    subprocess.run(cli(sharded, "--workers", "2"), check=True, timeout=120)
    assert tree(sharded) == tree(reference)
    out = tmp_path / "killed"
    killer = tmp_path / "killer.py"
    killer.write_text(KILLER)
    rng = np.random.default_rng(12)
    n_files = len(tree(reference))
    for _ in range(2):  # killed at a random file write (a temporary file left behind)
        n = int(rng.integers(1, n_files // 2))
        r = subprocess.run([sys.executable, str(killer), str(n)] + cli(out)[3:], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, timeout=120)  # fmt: skip
        assert r.returncode == -signal.SIGKILL
    proc = subprocess.Popen(cli(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(float(rng.uniform(0.5, 1.0)))  # and once from outside, at a random time
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    subprocess.run(cli(out), check=True, timeout=120)
    assert tree(out) == tree(reference)


@pytest.mark.slow
def test_ray_gives_the_same_bytes(reference: Path, tmp_path: Path):
    pytest.importorskip("ray")
    out = tmp_path / "ray"
    env = {**os.environ, "RAY_AUTH_MODE": "disabled"}
    subprocess.run(cli(out, "--ray", "local"), check=True, timeout=300, env=env, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)  # fmt: skip
    assert tree(out) == tree(reference)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"scenario": "lake"}, "no path"),
        ({"vessel": "cybership2"}, "dataset vessel"),
        ({"frame_dt_s": 0.015}, "frame_dt_s"),
    ],
)
def test_bad_run_inputs_are_refused_before_anything_is_written(tmp_path: Path, kwargs: dict, field: str):
    base = {"scenario": "pcg:3:4", "frames": 2, "poses": "run", "width": 16, "height": 12, "traffic": 0,
            "buoys": 0, "lidar": False, "radar": False}  # fmt: skip
    out = tmp_path / "never"
    with pytest.raises(ValueError, match=field):
        generate_dataset(DatasetConfig(**{**base, **kwargs}), out, progress_bar=False)
    assert not out.exists()
