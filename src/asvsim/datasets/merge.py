"""Summary files of a dataset (COCO, nav CSV), written as streams from the per-frame labels.

The frames' labels are read one at a time and their records written straight to the output file,
so merging a dataset of any size holds one frame in memory. `write_json_stream` writes exactly the
bytes that `json.dumps(obj, sort_keys=True, indent=1)` gives for the whole object (the format the
dataset has always had), with the values of chosen keys produced lazily by iterators.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterable, Iterator, Mapping
from pathlib import Path
from typing import IO, Any

from asvsim.datasets.io import atomic_open

NAV_HEADER = (
    "frame,time_s,x_n,y_n,psi_rad,u_mps,v_mps,r_radps,latitude_deg,longitude_deg,altitude_m,"
    "gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z"
)


def _dump(value: Any, depth: int) -> str:
    """`value` as json.dumps(indent=1, sort_keys=True) would nest it `depth` levels deep."""
    text = json.dumps(value, sort_keys=True, indent=1)
    return text.replace("\n", "\n" + " " * depth)


def write_json_stream(fh: IO[str], obj: Mapping[str, Any], lazy: Mapping[str, Callable[[], Iterable[Any]]]) -> None:
    """Write `obj` (a dict with str keys) as sorted, 1-space indented JSON with a final newline.

    The value of each key in `lazy` is a list whose items come from calling `lazy[key]()`; they are
    written one by one and never held together.
    """
    keys = sorted(set(obj) | set(lazy))
    if not keys:
        fh.write("{}\n")
        return
    fh.write("{\n")
    for i, key in enumerate(keys):
        fh.write(f" {json.dumps(key)}: ")
        if key in lazy:
            first = True
            for item in lazy[key]():
                fh.write("[\n  " if first else ",\n  ")
                fh.write(_dump(item, 2))
                first = False
            fh.write("[]" if first else "\n ]")
        else:
            fh.write(_dump(obj[key], 1))
        fh.write(",\n" if i < len(keys) - 1 else "\n")
    fh.write("}\n")


def _labels(out: Path, frames: int) -> Iterator[tuple[int, dict]]:
    for k in range(frames):
        yield k, json.loads((out / "labels" / f"{k:06d}.json").read_text())


def _coco_images(out: Path, frames: int) -> Iterator[dict]:
    for k, lab in _labels(out, frames):
        img = lab["image"]
        yield {"id": k + 1, "file_name": img["file_name"], "width": img["width"], "height": img["height"]}


def _coco_annotations(out: Path, frames: int) -> Iterator[dict]:
    n = 0
    for k, lab in _labels(out, frames):
        for b in lab["boxes"]:
            x1, y1, x2, y2 = b["bbox_xyxy"]
            n += 1
            yield {
                "id": n,
                "image_id": k + 1,
                "category_id": b["class_id"],
                "bbox": [x1, y1, x2 - x1 + 1, y2 - y1 + 1],
                "area": b["area_px"],
                "iscrowd": 0,
                "segmentation": b["rle"],
                "attributes": {"name": b["name"], "distance_m": b["distance_m"]},
            }


def write_coco(out_dir: str | os.PathLike, frames: int, info: dict, categories: list[dict]) -> None:
    """annotations/coco.json of frames 0..frames-1 (boxes and RLE masks from each labels JSON)."""
    out = Path(out_dir)
    lazy = {"images": lambda: _coco_images(out, frames), "annotations": lambda: _coco_annotations(out, frames)}
    with atomic_open(out / "annotations" / "coco.json") as fh:
        write_json_stream(fh, {"info": info, "categories": categories}, lazy)


def write_nav_csv(out_dir: str | os.PathLike, frames: int) -> None:
    """nav.csv: one row per frame, the ego's pose and velocity and, where present, GNSS/IMU values."""
    out = Path(out_dir)
    with atomic_open(out / "nav.csv") as fh:
        fh.write(NAV_HEADER + "\n")
        for k, lab in _labels(out, frames):
            e = lab["ego"]
            row = [float(lab["time_s"])] + e["eta_n"] + e["nu_b"]
            nv = lab.get("nav")
            if nv is not None:
                row += [nv["latitude_deg"], nv["longitude_deg"], nv["altitude_m"]]
                row += nv["imu_angular_velocity_b"] + nv["imu_linear_acceleration_b"]
            fh.write(",".join([str(k)] + [repr(float(x)) for x in row]) + "\n")
