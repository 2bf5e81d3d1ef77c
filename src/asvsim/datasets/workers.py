"""Running the frames of a dataset: in this process, in local worker processes, or as Ray tasks.

The frames to make are produced lazily in chunks (nothing of size `frames` is built up front), and
at most a few chunks per worker are in flight at once, so memory stays bounded however many frames
are asked for. Progress is reported in frames through a callback.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

#: Chunks in flight per worker process or Ray task slot.
IN_FLIGHT_PER_WORKER = 2
#: Most local worker processes.
MAX_WORKERS = 256


def count_done(out_dir: str | os.PathLike, frames: int) -> int:
    """How many of frames 0..frames-1 are done (their labels JSON exists), without listing them."""
    labels = Path(out_dir) / "labels"
    if not labels.is_dir():
        return 0
    n = 0
    with os.scandir(labels) as it:
        for entry in it:
            stem, dot, ext = entry.name.partition(".")
            if dot and ext == "json" and len(stem) == 6 and stem.isdigit() and int(stem) < frames:
                n += 1
    return n


def todo_chunks(done: Callable[[int], bool], frames: int, chunk: int) -> Iterator[list[int]]:
    """The frames 0..frames-1 that are not `done`, lazily, `chunk` at a time."""
    buf: list[int] = []
    for k in range(frames):
        if not done(k):
            buf.append(k)
            if len(buf) == chunk:
                yield buf
                buf = []
    if buf:
        yield buf


def _init_local_worker() -> None:
    """One rasteriser thread per worker process (Mesa llvmpipe), unless the user set it.

    The processes already use the cores. The images do not depend on the thread count.
    """
    os.environ.setdefault("LP_NUM_THREADS", "1")


def run_local(
    make: Callable[[str, str, Sequence[int]], list[int]],
    cfg_json: str,
    out: str,
    chunks: Iterator[list[int]],
    workers: int,
    progress: Callable[[int], None],
) -> None:
    """Make the chunks with `make(cfg_json, out, frames)` here (`workers` = 1) or in processes.

    `make` must be a module-level function (it is sent to spawned processes by reference).
    """
    if workers <= 1:
        for c in chunks:
            progress(len(make(cfg_json, out, c)))
        return
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

    with ProcessPoolExecutor(
        max_workers=workers, mp_context=mp.get_context("spawn"), initializer=_init_local_worker
    ) as ex:
        pending: set[Future] = set()
        for c in chunks:
            pending.add(ex.submit(make, cfg_json, out, c))
            if len(pending) >= IN_FLIGHT_PER_WORKER * workers:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    progress(len(f.result()))
        for f in wait(pending).done:
            progress(len(f.result()))


def connect_ray(address: str) -> None:
    """Start or join Ray ("local" or "" starts one on this machine).

    Raises:
        ValueError: Ray is not installed, or no Ray cluster answers at `address`.
    """
    try:
        import ray
    except ImportError as exc:
        raise ValueError("--ray needs the Ray package: pip install 'asvsim[ray]'") from exc
    if ray.is_initialized():
        return
    try:
        if address in ("local", ""):
            ray.init(include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
    except Exception as exc:  # noqa: BLE001 - Ray raises several types for an unreachable cluster
        raise ValueError(
            f"--ray {address!r}: cannot reach a Ray cluster there ({type(exc).__name__}: {exc}); "
            "give a running cluster's address (host:port) or 'local'"
        ) from exc


def run_ray(
    render: Callable[[str, Sequence[int]], list[dict[str, bytes]]],
    write: Callable[[dict[str, bytes]], None],
    cfg_json: str,
    chunks: Iterator[list[int]],
    address: str,
    progress: Callable[[int], None],
) -> None:
    """Make the chunks as Ray tasks `render(cfg_json, frames)`; this process `write`s their files."""
    connect_ray(address)
    import ray

    slots = max(1, int(ray.cluster_resources().get("CPU", 1)))
    task = ray.remote(render)
    pending: list = []

    def collect_one() -> None:
        nonlocal pending
        ready, pending = ray.wait(pending, num_returns=1)
        frames = ray.get(ready[0])
        for files in frames:
            write(files)
        progress(len(frames))

    for c in chunks:
        pending.append(task.remote(cfg_json, c))
        if len(pending) >= IN_FLIGHT_PER_WORKER * slots:
            collect_one()
    while pending:
        collect_one()
