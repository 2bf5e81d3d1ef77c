"""Segmentation metrics on hand-made masks equal their hand-computed values; the CLI reads PNGs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from asvsim.cli.main import main
from asvsim.datasets.io import atomic_write, encode_png
from asvsim.datasets.metrics import class_ids, segmentation_metrics
from asvsim.world.scene import SemanticClass

W, S, V, B = int(SemanticClass.WATER), int(SemanticClass.SKY), int(SemanticClass.VESSEL), int(SemanticClass.BUOY)


def hand_pair():
    # 4 x 5 ground truth: row 0 sky, rows 1-3 water with a 2-px vessel and a 1-px buoy.
    gt = np.array([[S, S, S, S, S], [W, W, V, V, W], [W, W, W, B, W], [W, W, W, W, W]])
    pred = np.array(
        [
            [S, S, S, S, W],  # one sky pixel predicted as water
            [W, V, V, W, W],  # vessel shifted left by one
            [W, W, W, V, W],  # buoy called a vessel (still an obstacle)
            [S, W, W, W, W],
        ]
    )  # one water pixel predicted as sky
    return pred, gt


def test_hand_computed_values():
    pred, gt = hand_pair()
    res = segmentation_metrics([(pred, gt)], ["water", "sky", "obstacle", "vessel"])
    # water: gt 12 px; pred water 13 px; TP: gt water & pred water = 12 - 1 (row3 col0) - 1 (row1 col1)
    assert res["water"]["tp"] == 10 and res["water"]["fp"] == 2 and res["water"]["fn"] == 2
    assert res["water"]["iou"] == pytest.approx(10 / 14)
    assert res["water"]["precision"] == pytest.approx(10 / 12) and res["water"]["recall"] == pytest.approx(10 / 12)
    assert (res["sky"]["tp"], res["sky"]["fp"], res["sky"]["fn"]) == (4, 1, 1)
    assert res["sky"]["iou"] == pytest.approx(4 / 6)
    # obstacle: gt {V,V,B} at (1,2),(1,3),(2,3); pred {V,V,V} at (1,1),(1,2),(2,3)
    assert (res["obstacle"]["tp"], res["obstacle"]["fp"], res["obstacle"]["fn"]) == (2, 1, 1)
    assert res["obstacle"]["iou"] == pytest.approx(0.5)
    assert (res["vessel"]["tp"], res["vessel"]["fp"], res["vessel"]["fn"]) == (1, 2, 1)
    assert res["vessel"]["precision"] == pytest.approx(1 / 3) and res["vessel"]["recall"] == pytest.approx(0.5)
    assert res["mean"]["iou"] == pytest.approx(np.mean([10 / 14, 4 / 6, 0.5, 0.25]))
    assert res["pixels"] == 20 and res["images"] == 1


def test_perfect_and_empty_classes():
    _, gt = hand_pair()
    res = segmentation_metrics([(gt, gt), (gt, gt)], ["water", "sky", "obstacle", "bridge"])
    for c in ("water", "sky", "obstacle"):
        assert res[c]["iou"] == 1.0 and res[c]["precision"] == 1.0 and res[c]["recall"] == 1.0
    assert res["bridge"]["iou"] is None and res["images"] == 2
    with pytest.raises(ValueError, match="unknown class"):
        class_ids("boat")
    with pytest.raises(ValueError, match="shape"):
        segmentation_metrics([(gt[:2], gt)], ["water"])


def test_cli_eval_seg(tmp_path, capsys):
    pred, gt = hand_pair()
    for k in range(2):
        atomic_write(tmp_path / "pred" / f"{k:06d}.png", encode_png(pred.astype(np.uint8)))
        atomic_write(tmp_path / "gt" / "semantic" / f"{k:06d}.png", encode_png(gt.astype(np.uint8)))
    rc = main(
        [
            "eval-seg",
            "--pred",
            str(tmp_path / "pred"),
            "--gt",
            str(tmp_path / "gt"),
            "--json",
            "--out",
            str(tmp_path / "m.json"),
        ]
    )
    assert rc == 0
    res = json.loads(capsys.readouterr().out)
    assert res["water"]["iou"] == pytest.approx(10 / 14) and res["images"] == 2
    assert json.loads((tmp_path / "m.json").read_text()) == res
    assert main(["eval-seg", "--pred", str(tmp_path / "pred"), "--gt", str(tmp_path / "gt")]) == 0
    assert "obstacle" in capsys.readouterr().out
    assert main(["eval-seg", "--pred", str(tmp_path / "pred"), "--gt", str(tmp_path / "gt"), "--classes", "boat"]) == 2
