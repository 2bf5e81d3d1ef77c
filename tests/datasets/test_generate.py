"""Dataset generation: labels consistent with the images, COCO loads, resume after kills is
byte-identical, and sharding does not change the bytes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from render_check import needs_egl

from asvsim.datasets.generate import DatasetConfig, generate_dataset
from asvsim.datasets.io import encode_png, sha256_file

pytestmark = needs_egl

ARGS = [
    "--scenario",
    "pcg:3:4",
    "--frames",
    "8",
    "--seed",
    "5",
    "--width",
    "96",
    "--height",
    "72",
    "--traffic",
    "2",
    "--buoys",
    "4",
]


def cli(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "asvsim.cli.main", "dataset", *ARGS, "--out", str(out), "--quiet", *extra]


def tree(root: Path) -> dict[str, str]:
    return {p.relative_to(root).as_posix(): sha256_file(p) for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ref")
    subprocess.run(cli(out), check=True, timeout=120)
    return out


def test_labels_match_images_and_coco_loads(reference: Path):
    import imageio.v3 as iio
    from pycocotools import mask as mask_util
    from pycocotools.coco import COCO

    manifest = json.loads((reference / "manifest.json").read_text())
    assert manifest["seed"] == 5 and manifest["frames"] == 8 and manifest["scenario"] == "pcg:3:4"
    for rel, digest in manifest["files"].items():
        assert sha256_file(reference / rel) == digest
    coco = COCO(str(reference / "annotations" / "coco.json"))
    assert len(coco.getImgIds()) == 8
    n_boxes = 0
    for k in range(8):
        lab = json.loads((reference / "labels" / f"{k:06d}.json").read_text())
        ids = iio.imread(reference / "instance" / f"{k:06d}.png")
        assert ids.shape == (72, 96) and ids.dtype == np.uint16
        seg = iio.imread(reference / "segmentation" / f"{k:06d}.png")
        depth_cm = iio.imread(reference / "depth" / f"{k:06d}.png")
        for b in lab["boxes"]:
            m = ids == b["seg_id"]
            rows, cols = np.nonzero(m)
            assert b["bbox_xyxy"] == [cols.min(), rows.min(), cols.max(), rows.max()]
            assert np.array_equal(mask_util.decode(b["rle"]).astype(bool), m)
            assert b["mask_distance_m"] == pytest.approx(depth_cm[m].min() / 100.0, abs=0.006)
            n_boxes += 1
        # segmentation colour of each pixel is the colour-map row of its id
        rows = [line.split(",") for line in (reference / "segmentation_colormap_list.csv").read_text().split()[1:]]
        cmap = np.array([[int(r[1]), int(r[2]), int(r[3])] for r in rows])
        assert np.array_equal(seg, cmap[ids])
        anns = coco.loadAnns(coco.getAnnIds(imgIds=[k + 1]))
        assert len(anns) == len(lab["boxes"])
        for a in anns:
            assert coco.annToMask(a).sum() == a["area"]
        yolo = (reference / "yolo" / f"{k:06d}.txt").read_text().split("\n")
        assert len([y for y in yolo if y]) == len(lab["boxes"])
        assert (reference / "lidar" / f"{k:06d}.npz").exists() and (reference / "lidar" / f"{k:06d}.ply").exists()
    assert n_boxes > 0  # the seed puts traffic / buoys in view
    nav = (reference / "nav.csv").read_text().strip().split("\n")
    assert len(nav) == 9


KILLER = """
import os, signal, sys
n = int(sys.argv[1])
count = [0]
real_replace = os.replace
def replace(a, b):
    count[0] += 1
    if count[0] == n:  # die after the temporary file is written, before it is renamed
        os.kill(os.getpid(), signal.SIGKILL)
    real_replace(a, b)
os.replace = replace
from asvsim.cli.main import main
sys.exit(main(sys.argv[2:]))
"""


def test_killed_runs_resume_to_identical_bytes_and_sharding_invariant(reference: Path, tmp_path: Path):
    out = tmp_path / "killed"
    killer = tmp_path / "killer.py"
    killer.write_text(KILLER)
    rng = np.random.default_rng(11)
    n_files = len(tree(reference))
    kills = 0
    for _ in range(3):  # killed at a random file write (with a temporary file left behind)
        n = int(rng.integers(1, n_files // 3))
        cmd = [sys.executable, str(killer), str(n)] + cli(out)[3:]
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
        kills += r.returncode == -signal.SIGKILL
    assert kills == 3
    assert not (out / "manifest.json").exists()
    proc = subprocess.Popen(cli(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(float(rng.uniform(0.2, 0.5)))  # and once from outside, at a random time
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    subprocess.run(cli(out), check=True, timeout=120)
    assert tree(out) == tree(reference)
    sharded = tmp_path / "sharded"
    subprocess.run(cli(sharded, "--workers", "2"), check=True, timeout=120)
    assert tree(sharded) == tree(reference)


def test_ray_gives_the_same_bytes(reference: Path, tmp_path: Path):
    pytest.importorskip("ray")
    out = tmp_path / "ray"
    env = {**os.environ, "RAY_AUTH_MODE": "disabled"}
    subprocess.run(
        cli(out, "--ray", "local"),
        check=True,
        timeout=300,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    assert tree(out) == tree(reference)


def test_resume_refuses_other_arguments(reference: Path, tmp_path: Path):
    cfg = DatasetConfig.from_json(json.loads((reference / "config.json").read_text()))
    other = DatasetConfig(**{**cfg.to_json(), "seed": 6, "box_classes": cfg.box_classes})
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(reference, copy)
    with pytest.raises(ValueError, match="seed"):
        generate_dataset(other, copy, progress_bar=False)


def test_config_validation():
    with pytest.raises(ValueError, match="frames"):
        DatasetConfig("pcg:1", 0)
    with pytest.raises(ValueError, match="poses"):
        DatasetConfig("pcg:1", 1, poses="spiral")
    with pytest.raises(ValueError, match="camera"):
        DatasetConfig("pcg:1", 1, camera="roof")
    with pytest.raises(ValueError, match="box_classes"):
        DatasetConfig("pcg:1", 1, box_classes=("boat",))
    assert DatasetConfig("pcg:1", 1, camera="4").camera == "back_center"


def test_png_encoder_roundtrip():
    import imageio.v3 as iio

    rng = np.random.default_rng(0)
    for img in (
        rng.integers(0, 256, (7, 5, 3), dtype=np.uint8),
        rng.integers(0, 65536, (4, 9), dtype=np.uint16),
        rng.integers(0, 256, (3, 3), dtype=np.uint8),
    ):
        back = iio.imread(encode_png(img), extension=".png")
        assert back.dtype == img.dtype and np.array_equal(back, img)
    assert encode_png(img) == encode_png(img.copy())


def test_path_mode_sails_the_path_and_random_mode_stays_in_free_water():
    from shapely.geometry import Point

    from asvsim.datasets.generate import DatasetWorld

    w = DatasetWorld(
        DatasetConfig(
            "port",
            3,
            poses="path",
            width=32,
            height=24,
            traffic=0,
            buoys=0,
            lidar=False,
            radar=False,
            speed_mps=3.0,
            frame_dt_s=2.0,
        )
    )
    rng = np.random.default_rng(0)
    # port's path runs from the vessel's start (0, 0) north to the goal (1000, 0)
    for k in range(5):
        np.testing.assert_allclose(w.ego_pose(k, rng), [6.0 * k, 0.0, 0.0], atol=1e-9)
    back = w.ego_pose(int(1000 / 6.0) + 10, rng)  # past the goal it sails back, heading south
    assert abs(abs(back[2]) - np.pi) < 1e-9
    r = DatasetWorld(DatasetConfig("lake", 3, width=32, height=24, lidar=False, radar=False))
    for k in range(20):
        eta = r.ego_pose(k, np.random.default_rng(k))
        assert r.free_water.contains(Point(eta[:2]))
    with pytest.raises(ValueError, match="no path"):
        DatasetWorld(DatasetConfig("lake", 1, poses="path", lidar=False, radar=False))


def test_traffic_3d_boxes_project_into_their_2d_boxes(reference: Path):
    checked = 0
    for k in range(8):
        lab = json.loads((reference / "labels" / f"{k:06d}.json").read_text())
        for b in lab["boxes"]:
            b3 = b.get("box3d")
            if b3 is None or b["class"] != "vessel" or None in b3["corners_uv"]:
                continue
            x1, y1, x2, y2 = b["bbox_xyxy"]
            if x1 == 0 or y1 == 0 or x2 == 95 or y2 == 71:
                continue  # cut by the image border
            c = np.array(b3["corners_uv"])
            # the visible silhouette lies inside the projected 3-D box (plus a pixel)
            assert c[:, 0].min() - 1 <= x1 and x2 + 1 <= c[:, 0].max() + 1
            assert c[:, 1].min() - 1 <= y1 and y2 + 1 <= c[:, 1].max() + 1
            checked += 1
    assert checked > 0


def test_cli_errors_name_the_problem(tmp_path: Path, capsys):
    from asvsim.cli.main import main

    assert main(["dataset", "--scenario", "atlantis", "--frames", "1", "--out", str(tmp_path), "--quiet"]) == 2
    assert "atlantis" in capsys.readouterr().err
    assert main(["dataset", "--scenario", "pcg:1", "--frames", "0", "--out", str(tmp_path), "--quiet"]) == 2
    assert "frames" in capsys.readouterr().err
