"""Pixel-wise segmentation metrics: per-class IoU, precision and recall (the paper's Table 2).

For a class c over all pixels of all images: TP = pred c and gt c, FP = pred c and gt not c,
FN = pred not c and gt c; IoU = TP / (TP + FP + FN), precision = TP / (TP + FP),
recall = TP / (TP + FN) (None where the denominator is 0). Pixels whose ground truth is in no
evaluated class (`ignore`) are left out of every count.

Classes are given as names; each name maps to a set of `SemanticClass` ids: the names of
`SemanticClass` ("water", "sky", "vessel", ...) plus "obstacle" = every class that is neither water
nor sky (what a water / sky / obstacle segmenter predicts). Label images are `semantic/*.png` files
of an asvsim dataset (uint8 `SemanticClass` per pixel) or any PNGs with the same coding.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asvsim.world.scene import SemanticClass

_BACKGROUND = {int(SemanticClass.WATER), int(SemanticClass.SKY)}


def class_ids(name: str) -> frozenset[int]:
    """The SemanticClass ids a class name stands for ("obstacle": all but water and sky)."""
    key = name.strip().lower()
    if key == "obstacle":
        return frozenset(int(c) for c in SemanticClass if int(c) not in _BACKGROUND)
    for c in SemanticClass:
        if c.name.lower() == key:
            return frozenset({int(c)})
    allowed = ["obstacle"] + [c.name.lower() for c in SemanticClass]
    raise ValueError(f"unknown class {name!r}; allowed: {', '.join(allowed)}")


@dataclass
class ConfusionCounts:
    """Per-class TP / FP / FN pixel counts, accumulated over images."""

    names: tuple[str, ...]
    tp: np.ndarray
    fp: np.ndarray
    fn: np.ndarray
    pixels: int = 0

    @staticmethod
    def zeros(names: Sequence[str]) -> ConfusionCounts:
        """Empty counts for some class names."""
        z = np.zeros(len(names), dtype=np.int64)
        return ConfusionCounts(tuple(names), z.copy(), z.copy(), z.copy())

    def add(self, pred: np.ndarray, gt: np.ndarray) -> None:
        """Add one image pair (integer class-id arrays of equal shape)."""
        pred = np.asarray(pred)
        gt = np.asarray(gt)
        if pred.shape != gt.shape:
            raise ValueError(f"prediction shape {pred.shape} differs from ground truth shape {gt.shape}")
        sets = [class_ids(n) for n in self.names]
        evaluated = np.zeros(gt.shape, dtype=bool)
        for s in sets:
            evaluated |= np.isin(gt, list(s))
        self.pixels += int(evaluated.sum())
        for i, s in enumerate(sets):
            p = np.isin(pred, list(s)) & evaluated
            g = np.isin(gt, list(s))
            self.tp[i] += int(np.sum(p & g))
            self.fp[i] += int(np.sum(p & ~g))
            self.fn[i] += int(np.sum(~p & g))

    def table(self) -> dict:
        """{class: {"iou", "precision", "recall", "tp", "fp", "fn"}} plus "mean" of the defined ones."""

        def ratio(a: int, b: int) -> float | None:
            return float(a) / float(b) if b > 0 else None

        out: dict = {}
        for i, n in enumerate(self.names):
            tp, fp, fn = int(self.tp[i]), int(self.fp[i]), int(self.fn[i])
            out[n] = {
                "iou": ratio(tp, tp + fp + fn),
                "precision": ratio(tp, tp + fp),
                "recall": ratio(tp, tp + fn),
                "tp": tp,
                "fp": fp,
                "fn": fn,
            }
        mean = {}
        for key in ("iou", "precision", "recall"):
            vals = [out[n][key] for n in self.names if out[n][key] is not None]
            mean[key] = float(np.mean(vals)) if vals else None
        out["mean"] = mean
        return out


def segmentation_metrics(pairs: Iterable[tuple[np.ndarray, np.ndarray]], classes: Sequence[str]) -> dict:
    """Per-class IoU / precision / recall over (prediction, ground truth) image pairs."""
    for c in classes:
        class_ids(c)
    counts = ConfusionCounts.zeros(classes)
    n = 0
    for pred, gt in pairs:
        counts.add(pred, gt)
        n += 1
    res = counts.table()
    res["images"] = n
    res["pixels"] = counts.pixels
    return res


def _read_label_png(path: Path) -> np.ndarray:
    import imageio.v3 as iio

    img = np.asarray(iio.imread(path))
    if img.ndim == 3:  # a grey label saved as RGB(A): take the first channel
        img = img[..., 0]
    return img


def label_files(folder: str | os.PathLike) -> dict[str, Path]:
    """{stem: path} of the label PNGs of a folder (or of its `semantic/` subfolder if it has one)."""
    root = Path(folder)
    if not root.is_dir():
        raise FileNotFoundError(f"{root} is not a folder")
    if (root / "semantic").is_dir():
        root = root / "semantic"
    return {p.stem: p for p in sorted(root.glob("*.png"))}


def evaluate_folders(pred_dir: str | os.PathLike, gt_dir: str | os.PathLike, classes: Sequence[str]) -> dict:
    """Metrics over the images present in both folders (matched by file stem); ValueError if none."""
    pred = label_files(pred_dir)
    gt = label_files(gt_dir)
    common = sorted(set(pred) & set(gt))
    if not common:
        raise ValueError(f"no label PNGs with the same names in {pred_dir} and {gt_dir}")
    res = segmentation_metrics(((_read_label_png(pred[k]), _read_label_png(gt[k])) for k in common), classes)
    res["missing_predictions"] = len(set(gt) - set(pred))
    return res


def format_table(res: dict, classes: Sequence[str]) -> str:
    """A plain-text table of the per-class metrics (percent)."""

    def pct(v: float | None) -> str:
        return "   n/a" if v is None else f"{100.0 * v:6.2f}"

    lines = [f"{'class':<12} {'IoU %':>6} {'Prec %':>6} {'Rec %':>6}"]
    for c in list(classes) + ["mean"]:
        r = res[c]
        lines.append(f"{c:<12} {pct(r['iou'])} {pct(r['precision'])} {pct(r['recall'])}")
    lines.append(f"images: {res['images']}  pixels: {res['pixels']}")
    return "\n".join(lines)


def to_json(res: dict) -> str:
    """Canonical JSON of a metrics result."""
    return json.dumps(res, sort_keys=True, indent=1)
