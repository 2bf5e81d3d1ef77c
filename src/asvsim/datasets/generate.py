"""Labelled dataset generation (`asvsim dataset`): resumable, crash-safe, sharded, deterministic.

A vessel (the ego) sails through a scenario, on its path or at random poses, among traffic vessels
and buoys; every frame gets a camera capture (RGB, depth, segmentation), automatic labels, and, when
the sensors are available, a LiDAR scan with labels and a radar image.

Determinism: everything frame k shows is a pure function of (seed, k) (its random draws come from
`numpy.random.default_rng(SeedSequence([seed, 2, k]))`, buoys from `[seed, 1]`), so the frames can be
made in any order, by any number of processes or Ray workers, and the dataset's bytes are the same.
With poses "run" frame k is the state of one deterministic simulated run at t = k * frame_dt_s
(`asvsim.datasets.run`), so the same holds.

Layout of DIR (frame k is named `{k:06d}`):

    config.json                     the generation arguments (a resumed run must match them)
    rgb/k.png                       Scene image, RGB uint8
    depth/k.png                     planar depth, uint16 centimetres (65535: sky / beyond 655.34 m)
    segmentation/k.png              segmentation colours (colour map row = segmentation id)
    instance/k.png                  segmentation ids, uint16 (0 sky, 1 water, object i -> i + 2)
    semantic/k.png                  `SemanticClass` per pixel, uint8
    lidar/k.npz, lidar/k.ply        LiDAR returns (sensor frame) with instance ids / classes
    radar/k.png, radar/k.npz        radar image (uint8, radar at the centre, north up) and its
                                    detections (position_n, range_m, bearing_rad, area_m2, ...)
    yolo/k.txt                      YOLO boxes: class cx cy w h (normalised)
    labels/k.json                   everything else of the frame; written last (= frame done)
    annotations/coco.json           COCO instances (boxes + RLE masks) of all frames
    yolo/classes.txt                YOLO class names, one per line
    segmentation_colormap_list.csv  ObjectName,R,G,B per segmentation id (as ASVSim's script)
    nav.csv                         per-frame ego pose / velocity rows (GNSS/IMU ground truth)
    manifest.json                   seed, scenario, version, config, sha256 of every file

Crash safety: each file is written atomically (`asvsim.datasets.io.atomic_write`); a frame counts as
done when its labels JSON exists, and a resumed run re-makes the frames that are not done (their
files come out identical) and re-merges the summary files.

The output folder must be new, empty, or a dataset made by this writer (`asvsim.datasets.folder`):
any other folder is refused before anything is written, only the layout's files are listed in the
manifest, and only files the writer made are ever removed.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from asvsim.datasets.config import FORMAT, DatasetConfig, _class_names
from asvsim.datasets.folder import check_out_dir, dataset_files, remove_frames_from, remove_own_temporaries
from asvsim.datasets.io import (
    atomic_write,
    atomic_write_json,
    sha256_file,
)
from asvsim.datasets.merge import write_coco, write_nav_csv
from asvsim.datasets.workers import MAX_WORKERS, connect_ray, count_done, run_local, run_ray, todo_chunks
from asvsim.datasets.world import DatasetWorld
from asvsim.sensors.camera.sensor import (
    segmentation_colormap,
    segmentation_names,
)
from asvsim.world.scene import SemanticClass

__all__ = ["DatasetConfig", "DatasetWorld", "generate_dataset", "iter_frames", "merge_dataset"]


# --------------------------------------------------------------------------------------------
# Workers (one world per process, cached)

_WORLDS: dict[str, DatasetWorld] = {}


def _is_dataset_config(d: dict) -> bool:
    """True if `d` (a parsed config.json) is a dataset config of ours."""
    try:
        DatasetConfig.from_json(d)
    except (TypeError, ValueError):
        return False
    return True


def _world_for(cfg_json: str) -> DatasetWorld:
    if cfg_json not in _WORLDS:
        _WORLDS.clear()
        _WORLDS[cfg_json] = DatasetWorld(DatasetConfig.from_json(json.loads(cfg_json)))
    return _WORLDS[cfg_json]


def make_frames(cfg_json: str, out_dir: str, frames: Sequence[int]) -> list[int]:
    """Make and write frames (the local worker entry point); returns the frames done."""
    world = _world_for(cfg_json)
    done = []
    for k in frames:
        write_frame(out_dir, world.make_frame(int(k)))
        done.append(int(k))
    return done


def render_frames(cfg_json: str, frames: Sequence[int]) -> list[dict[str, bytes]]:
    """Make frames and return their files.

    This is the Ray task body: the driver writes the files, so the cluster's nodes need no shared
    file system.
    """
    world = _world_for(cfg_json)
    return [world.make_frame(int(k)) for k in frames]


def write_frame(out_dir: str | os.PathLike, files: dict[str, bytes]) -> None:
    """Write one frame's files atomically, in order (the labels JSON, last, marks it done)."""
    for rel, data in files.items():
        atomic_write(os.path.join(out_dir, rel), data)


def frame_done(out_dir: str | os.PathLike, k: int) -> bool:
    """True if frame k is complete (its labels JSON, written last, exists)."""
    return os.path.exists(os.path.join(out_dir, "labels", f"{k:06d}.json"))


def generate_dataset(
    cfg: DatasetConfig,
    out_dir: str | os.PathLike,
    workers: int = 1,
    ray_address: str | None = None,
    chunk: int = 4,
    progress_bar: bool = True,
) -> dict:
    """Make (or resume) a dataset; returns the manifest.

    Args:
        cfg: what to make.
        out_dir: the dataset folder; if it holds a dataset of the same config (frames may differ),
            the missing frames are made and the summary files re-merged.
        workers: local processes (1 to 256) when `ray_address` is None.
        ray_address: run the frame chunks as Ray tasks on this cluster ("local" starts one here).
        chunk: frames per task.
        progress_bar: show a progress bar on stderr (only on a terminal, never in CI logs).
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
        raise ValueError(f"dataset workers must be an integer in [1, {MAX_WORKERS}], got {workers!r}")
    if isinstance(chunk, bool) or not isinstance(chunk, int) or not 1 <= chunk <= 1024:
        raise ValueError(f"dataset chunk must be an integer in [1, 1024] frames, got {chunk!r}")
    out = check_out_dir(out_dir, _is_dataset_config)
    cfg_path = out / "config.json"
    resumed = cfg_path.exists()
    if resumed:
        old = json.loads(cfg_path.read_text())
        diff = sorted(k for k in set(old) | set(cfg.to_json()) if k != "frames" and old.get(k) != cfg.to_json().get(k))
        if diff:
            raise ValueError(
                f"{out} holds a dataset made with other arguments ({', '.join(diff)} differ); "
                "use another --out or the same arguments"
            )
    # Build the world before writing anything: a config that cannot be made leaves no trace.
    _world_for(json.dumps(cfg.to_json(), sort_keys=True))
    if ray_address is not None:
        connect_ray(ray_address)
    out.mkdir(parents=True, exist_ok=True)
    if resumed:
        remove_own_temporaries(out)
        remove_frames_from(out, cfg.frames)
    atomic_write_json(cfg_path, cfg.to_json())
    cfg_json = json.dumps(cfg.to_json(), sort_keys=True)
    done = count_done(out, cfg.frames)
    from asvsim.viz.progress import progress_bar as make_bar

    bar = make_bar(cfg.frames, desc="dataset", unit="frame", initial=done, quiet=not progress_bar)
    progress = bar.update
    try:
        if done < cfg.frames:
            chunks = todo_chunks(lambda k: frame_done(out, k), cfg.frames, chunk)
            if ray_address is not None:
                run_ray(render_frames, lambda files: write_frame(out, files), cfg_json, chunks, ray_address, progress)
            else:
                run_local(make_frames, cfg_json, str(out), chunks, workers, progress)
    finally:
        bar.close()
    return merge_dataset(cfg, out)


def merge_dataset(cfg: DatasetConfig, out_dir: str | os.PathLike) -> dict:
    """Write the summary files from the per-frame files.

    The summary files are COCO, YOLO classes, colour-map CSV, nav CSV and manifest. Deterministic,
    so re-merging after a crash gives the same bytes.
    """
    out = Path(out_dir)
    cls_names = _class_names()
    info = {"description": f"asvsim dataset of {cfg.scenario}", "version": FORMAT}
    categories = [
        {"id": int(c), "name": c.name.lower(), "supercategory": "object"}
        for c in SemanticClass
        if c.name.lower() in cfg.box_classes
    ]
    write_coco(out, cfg.frames, info, categories)
    write_nav_csv(out, cfg.frames)
    atomic_write(out / "yolo" / "classes.txt", ("\n".join(cls_names) + "\n").encode())
    seg = segmentation_names(_world_for(json.dumps(cfg.to_json(), sort_keys=True)).objects)
    cmap = segmentation_colormap(len(seg))
    rows = ["ObjectName,R,G,B"] + [f"{n},{c[0]},{c[1]},{c[2]}" for n, c in zip(seg, cmap.tolist(), strict=True)]
    atomic_write(out / "segmentation_colormap_list.csv", ("\n".join(rows) + "\n").encode())
    from asvsim import __version__

    files = {rel: sha256_file(out / rel) for rel in dataset_files(out) if rel != "manifest.json"}
    manifest = {
        "format": FORMAT,
        "asvsim_version": __version__,
        "seed": cfg.seed,
        "scenario": cfg.scenario,
        "frames": cfg.frames,
        "config": cfg.to_json(),
        "files": files,
    }
    atomic_write_json(out / "manifest.json", manifest)
    return manifest


def iter_frames(out_dir: str | os.PathLike) -> Iterable[dict]:
    """The labels of each finished frame of a dataset, in frame order."""
    for p in sorted(Path(out_dir, "labels").glob("*.json")):
        yield json.loads(p.read_text())
