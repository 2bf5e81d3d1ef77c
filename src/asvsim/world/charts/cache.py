"""Content hash and on-disk cache of chart worlds.

`content_hash(paths, options)`: sha256 hex over a format tag, the bytes of every file that goes
into the world (an S-57 cell with its update files, in order) and the options as canonical JSON.
File names and folders are not part of it: the same files and options give the same hash anywhere.

`load_chart_world(paths, options, cache_dir=None)`: the `ChartWorld` from the cache
(`<cache_dir>/<hash>.pkl`) when present, else built and stored there, with its static triangle mesh
(so a cached world is ready for LiDAR, radar and cameras without rebuilding it). Default folder:
`$ASVSIM_CACHE_DIR/charts`, else `~/.cache/asvsim/charts`. The files are Python pickles written by
asvsim itself: only point the cache at a folder you trust (as for any pickle).
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
from collections.abc import Callable, Sequence
from pathlib import Path

from asvsim.world.charts.build import ChartOptions, ChartWorld, build_from_sources, read_sources
from asvsim.world.charts.reader import detect_format, s57_update_files

#: Bumped whenever a change to the builder changes the world made from the same files.
CACHE_VERSION = "asvsim-chart-v1"


def input_files(path: str | Path) -> tuple[Path, ...]:
    """The files a source consists of (an S-57 cell and its updates; else the file)."""
    p = Path(path)
    if not p.is_file():
        if not p.exists():
            raise FileNotFoundError(f"chart file {str(p)!r} does not exist")
        raise ValueError(f"{p}: not a file")
    return (p, *s57_update_files(p)) if detect_format(p) == "s57" else (p,)


def content_hash(paths: Sequence[str | Path], options: ChartOptions) -> str:
    """sha256 hex of the input files' bytes and the options (see the module docstring)."""
    h = hashlib.sha256(CACHE_VERSION.encode())
    for path in paths:
        for f in input_files(path):
            h.update(b"file" + hashlib.sha256(f.read_bytes()).digest())
        h.update(b"end-source")
    h.update(json.dumps(options.key(), sort_keys=True).encode())
    return h.hexdigest()


def default_cache_dir() -> Path:
    """`$ASVSIM_CACHE_DIR/charts`, else `~/.cache/asvsim/charts`."""
    base = os.environ.get("ASVSIM_CACHE_DIR")
    return (Path(base) if base else Path.home() / ".cache" / "asvsim") / "charts"


def load_chart_world(
    paths: Sequence[str | Path], options: ChartOptions | None = None, cache_dir: str | Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[ChartWorld, bool]:
    """(world, from_cache): the cached world of these files and options, or a fresh build (then stored).

    `progress(stage)` is called after each build stage (`build.build_stages`), not for a cached world.
    """
    opts = options or ChartOptions()
    if not paths:
        raise ValueError("chart: name at least one chart or map file")
    digest = content_hash(paths, opts)
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    file = folder / f"{digest}.pkl"
    if file.is_file():
        try:
            with file.open("rb") as fh:
                world = pickle.load(fh)
            if isinstance(world, ChartWorld) and world.hash == digest:
                return world, True
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError):
            pass  # a stale or damaged entry is rebuilt
    world = build_from_sources(read_sources(paths, progress), opts, digest, progress)
    world.scene.static_mesh()  # stored with it: a cached world is ready for the sensors
    folder.mkdir(parents=True, exist_ok=True)
    tmp = file.with_suffix(f".tmp{os.getpid()}")
    with tmp.open("wb") as fh:
        pickle.dump(world, fh, protocol=pickle.HIGHEST_PROTOCOL)
    tmp.replace(file)
    return world, False
