"""Recording overhead benchmark (`asvsim bench recording`, `python benchmarks/bench_recording.py`).

What "recording at 10 Hz adds to a run's wall time" means here: the port scenario with the ego's
default LiDAR (16 channels x 512 = 8,192 rays at 10 Hz) and a radar (36 rpm, 1,024 px display)
attached runs `run_s` simulated seconds twice, back to back in one process:

* plain: `Simulator.run_for(run_s)` - the run with the same sensors, nothing recorded;
* recorded: the same run stepped by a `RunRecorder` at 10 Hz into one sink (MCAP or Rerun
  `.rrd`), closed (file complete) before the clock stops.

The overhead is recorded / plain - 1, in wall time and in CPU time of the process (all threads:
the recorder's writer and the libraries' own threads count). The figures are the medians over
the repetitions of each repetition's ratio.

How plain and recorded are timed (`method`):

* "interleaved" (default): two simulators side by side in one process, one plain, one recorded,
  advanced in turn by `segments` equal slices of the run (order ABBA: plain, recorded, recorded,
  plain, ...), each slice timed. A recorded slice ends with `RunRecorder.flush(sinks=False)`: it
  waits until the writing thread has written every capture, so that this work (Python, holding
  the GIL) is counted in the slice and none spills into the next plain slice. The sinks' libraries'
  own threads (Rerun's batching and encoding, in Rust, without the GIL) are left running, as in a
  real run, where they overlap the simulation on another core; `close`, which waits for them,
  counts too. The recorded simulator's own steps are also timed, which splits the wall overhead
  into `recording_share` (the recorder's and the sinks' time over the plain run's: steady, a few
  tenths of a point between repetitions) and `steps_change` (the recorded simulator's steps against
  the plain one's: the machine's noise, plus what the recording does to the simulation's caches).
  The virtual machines this runs on change speed by 10-15 % over seconds to minutes: two 5-second
  runs one after the other see different machines; slices of half a second in both orders see
  nearer the same, but the wall overhead of one repetition still moves by +-5 points (all of it in
  `steps_change`), so take medians over many repetitions.
* "alternated": the two simulators alternate sample by sample (the plain one stepped by as many
  physics steps as the recorded one to its next sample), and the overhead is the recorded side's
  steps plus its captures over the plain side's steps. The steadiest figure (drift cancels within
  milliseconds), but it leaves out what the recording does to the simulation's caches (the plain
  steps run right after a capture too), and work on other threads (a background writer, the
  picture thread, Rerun's own threads) overlaps the plain side's steps and is not counted: a
  figure for the recording thread's own cost, not for the wall time.
* "sequential": the whole plain run, then the whole recorded run (the method before).

`--against SRC` measures another source tree (for example the code before a change) the same
way, in its own processes, alternating with this one: `old_*` and `new_*` figures side by side.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from typing import Any

from asvsim.cli.bench.video import port_sim

SINKS = ("mcap", "rrd", "none")
#: How plain and recorded runs are timed (module docstring).
METHODS = ("interleaved", "alternated", "sequential")
#: Also known: the same sinks forced onto the recording thread (`RunRecorder(background=False)`, `*_fg`) or
#: onto a background thread (`background=True`, `*_bg`); the plain names take the recorder's default
#: (MCAP and Rerun on the recording thread since the default changed, on a background thread before).
FOREGROUND = ("mcap_fg", "rrd_fg", "mcap_bg", "rrd_bg")




def _make_sinks(name: str, folder: str, k: int) -> Callable[[Any], list[Any]]:
    name = name.removesuffix("_fg").removesuffix("_bg")

    def make(sim: Any) -> list[Any]:
        if name == "mcap":
            from asvsim.viz.mcap_sink import McapSink

            return [McapSink(sim.scene, os.path.join(folder, f"{k}.mcap"))]
        if name == "rrd":
            from asvsim.viz.rerun_sink import RerunSink

            return [RerunSink(sim.scene, save_path=os.path.join(folder, f"{k}.rrd"))]
        return []  # "none": the recorder samples, no sink writes

    return make


def _where(background: bool | None) -> dict[str, Any]:
    """`RunRecorder`'s `background` argument: left out for the default (an older tree has another default)."""
    return {} if background is None else {"background": background}


def _drainer(rec: Any) -> Callable[[], None]:
    """A call that waits until `rec`'s writing thread has written every capture (`flush(sinks=False)`).

    Trees from before `RunRecorder.flush` (measured with `--against`): their writer's counts of
    captures handed over and written, where it has them.
    """
    if callable(getattr(rec, "flush", None)):
        return lambda: rec.flush(sinks=False)
    writer = getattr(rec, "_writer", None)
    if writer is None:
        return lambda: None
    if not all(hasattr(writer, a) for a in ("_group", "_queue", "_sent", "_done")):
        raise RuntimeError("this tree's recorder cannot be waited for: measure it with method='sequential'")

    def drain() -> None:
        if writer._group:
            writer._queue.put(writer._group)
            writer._group = []
        while writer._done < writer._sent and writer._thread.is_alive():
            time.sleep(0.0005)

    return drain


def timed_run(
    run_s: float, make_sinks: Callable[[Any], list[Any]] | None, rate_hz: float = 10.0, background: bool | None = None
) -> tuple[float, float]:
    """(wall s, process CPU s) of a `run_s` port run, recorded into `make_sinks(sim)` (None: plain)."""
    from asvsim.viz.recorder import RunRecorder

    sim = port_sim()
    w0, c0 = time.perf_counter(), time.process_time()
    if make_sinks is None:
        sim.run_for(run_s)
    else:
        rec = RunRecorder(sim, make_sinks(sim), rate_hz=rate_hz, **_where(background))
        rec.capture()
        while sim.time_s < run_s - 1e-9:
            sim.step(rec.steps_to_next_frame())
            rec.capture()
        rec.close()
    return time.perf_counter() - w0, time.process_time() - c0


class _Clock:
    """Wall and process-CPU seconds spent per side ("plain", "recorded") in timed calls."""

    def __init__(self) -> None:
        self.wall = {"plain": 0.0, "recorded": 0.0}
        self.cpu = {"plain": 0.0, "recorded": 0.0}

    def __call__(self, side: str, work: Callable[[], Any]) -> Any:
        """Run `work()`, add its wall and CPU time to `side`; returns what it returns."""
        w0, c0 = time.perf_counter(), time.process_time()
        out = work()
        self.wall[side] += time.perf_counter() - w0
        self.cpu[side] += time.process_time() - c0
        return out

    def totals(self) -> tuple[float, float, float, float]:
        """(plain wall s, plain CPU s, recorded wall s, recorded CPU s)."""
        return self.wall["plain"], self.cpu["plain"], self.wall["recorded"], self.cpu["recorded"]


def interleaved_run(
    run_s: float, make_sinks: Callable[[Any], list[Any]], segments: int = 12, rate_hz: float = 10.0,
    background: bool | None = None,
) -> tuple[float, float, float, float, float]:
    """(plain wall s, plain CPU s, recorded wall s, recorded CPU s, recorded steps' wall s) of two `run_s` port runs.

    A plain and a recorded simulator advance in turn by `run_s / segments` simulated seconds, in the
    order plain, recorded, recorded, plain, ... (see the module docstring); the last figure is the
    part of the recorded wall time spent in the recorded simulator's own steps.
    """
    from asvsim.viz.recorder import RunRecorder

    if not (isinstance(segments, int) and segments >= 2):
        raise ValueError(f"segments: must be an integer >= 2, got {segments!r}")
    plain, recorded = port_sim(), port_sim()
    timed = _Clock()
    steps_s = 0.0
    rec = timed("recorded", lambda: RunRecorder(recorded, make_sinks(recorded), rate_hz=rate_hz, **_where(background)))
    drain = _drainer(rec)
    timed("recorded", rec.capture)

    def plain_slice(t_end: float) -> None:
        plain.step(max(1, int(round((t_end - float(plain.time_s)) / float(plain.physics_dt)))))

    def recorded_slice(t_end: float) -> None:
        nonlocal steps_s
        while float(recorded.time_s) < t_end - 1e-9:
            t0 = time.perf_counter()
            recorded.step(rec.steps_to_next_frame())
            steps_s += time.perf_counter() - t0
            rec.capture()
        drain()

    for k in range(segments):
        t_end = run_s * (k + 1) / segments
        order = [("plain", plain_slice), ("recorded", recorded_slice)]
        for side, work in order if k % 2 == 0 else order[::-1]:
            timed(side, partial(work, t_end))
    timed("recorded", rec.close)
    return (*timed.totals(), steps_s)


def alternated_run(
    run_s: float, make_sinks: Callable[[Any], list[Any]], rate_hz: float = 10.0, background: bool | None = None
) -> tuple[float, float, float, float]:
    """(plain wall s, plain CPU s, recorded wall s, recorded CPU s): two `run_s` port runs, sample by sample."""
    from asvsim.viz.recorder import RunRecorder

    plain, recorded = port_sim(), port_sim()
    timed = _Clock()
    rec = timed("recorded", lambda: RunRecorder(recorded, make_sinks(recorded), rate_hz=rate_hz, **_where(background)))
    timed("recorded", rec.capture)

    def recorded_sample(k: int) -> None:
        recorded.step(k)
        rec.capture()

    while float(recorded.time_s) < run_s - 1e-9:
        k = rec.steps_to_next_frame()
        timed("plain", partial(plain.step, k))
        timed("recorded", partial(recorded_sample, k))
    timed("recorded", rec.close)
    return timed.totals()


def one_repetition(
    run_s: float, sinks: tuple[str, ...] = SINKS, method: str = "interleaved", segments: int = 12
) -> dict[str, float]:
    """One repetition: for each sink a plain run and a recorded run (`method`); the ratios - 1.

    Short warm-up runs first, so that neither side pays for compiling kernels or importing the sinks.
    """
    if method not in METHODS:
        raise ValueError(f"method: must be one of {list(METHODS)}, got {method!r}")
    out: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        timed_run(2.0, None)  # warm-up: compiled kernels, scene caches, the sinks' imports
        for k, name in enumerate(sinks):
            timed_run(1.0, _make_sinks(name, tmp, 100 + k))
        for k, name in enumerate(sinks):
            background = {"_fg": False, "_bg": True}.get(name[-3:])
            steps_s: float | None = None
            if method == "interleaved":
                plain_w, plain_c, rec_w, rec_c, steps_s = interleaved_run(
                    run_s, _make_sinks(name, tmp, k), segments, background=background
                )
            elif method == "alternated":
                plain_w, plain_c, rec_w, rec_c = alternated_run(run_s, _make_sinks(name, tmp, k), background=background)
            else:
                plain_w, plain_c = timed_run(run_s, None)
                rec_w, rec_c = timed_run(run_s, _make_sinks(name, tmp, k), background=background)
            if steps_s is not None:  # the wall overhead = the recording's share + the steps' change
                out[f"{name}_recording_share"] = (rec_w - steps_s) / plain_w
                out[f"{name}_steps_change"] = steps_s / plain_w - 1.0
            out[f"{name}_wall_overhead"] = rec_w / plain_w - 1.0
            out[f"{name}_cpu_overhead"] = rec_c / plain_c - 1.0
            out[f"{name}_plain_wall_s"] = plain_w
            out[f"{name}_wall_s"] = rec_w
    return out


def _child(src: str | None, run_s: float, sinks: tuple[str, ...], method: str, segments: int) -> dict[str, float]:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    args = f"({run_s!r}, {tuple(sinks)!r}, {method!r}, {segments!r})"
    code = f"import json; from asvsim.cli.bench.recording import one_repetition as f; print(json.dumps(f{args}))"
    if src is not None:  # the other tree may not have this module: run this file's function there
        code = f"import json, runpy; m = runpy.run_path({__file__!r}); print(json.dumps(m['one_repetition']{args}))"
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError(f"benchmark child failed ({src or 'this tree'}):\n{res.stderr[-2000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def _medians(reps: list[dict[str, float]], prefix: str) -> dict[str, float]:
    keys = reps[0].keys()
    return {f"{prefix}{k}": round(statistics.median(r[k] for r in reps), 3) for k in keys}


def run_benchmark(
    run_s: float = 60.0,
    repeats: int = 3,
    against: str | None = None,
    sinks: tuple[str, ...] = SINKS,
    quiet: bool = False,
    method: str = "interleaved",
    segments: int = 12,
) -> dict[str, Any]:
    """The overhead figures (medians over `repeats`); with `against`, old (that tree) and new side by side."""
    from asvsim.viz.progress import progress_bar

    if not (isinstance(repeats, int) and repeats >= 1):
        raise ValueError(f"repeats: must be an integer >= 1, got {repeats!r}")
    bad = [s for s in sinks if s not in SINKS + FOREGROUND]
    if bad:
        raise ValueError(f"sinks: unknown {bad}; known: {list(SINKS + FOREGROUND)}")
    if method not in METHODS:
        raise ValueError(f"method: must be one of {list(METHODS)}, got {method!r}")
    if not (isinstance(segments, int) and segments >= 2):
        raise ValueError(f"segments: must be an integer >= 2, got {segments!r}")
    trees: list[tuple[str, str | None]] = [("new_", None)] if against is None else [("old_", against), ("new_", None)]
    reps: dict[str, list[dict[str, float]]] = {p: [] for p, _ in trees}
    with progress_bar(repeats * len(trees), desc="bench recording", unit="rep", quiet=quiet) as bar:
        for _ in range(repeats):
            for prefix, src in trees:
                reps[prefix].append(_child(src, run_s, sinks, method, segments))
                bar.update(1)
    out: dict[str, Any] = {"run_s": run_s, "repeats": repeats, "rate_hz": 10.0, "method": method}
    if method == "interleaved":
        out["segments"] = segments
    for prefix, _ in trees:
        out |= _medians(reps[prefix], prefix if against is not None else "")
    return out


def main(argv: list[str] | None = None) -> int:
    """`python benchmarks/bench_recording.py [--against SRC] [--repeats N] [--run-s S] [--method M] [--quiet]`."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--against", help="another source tree (its `src` folder) measured alongside, as old_*")
    p.add_argument("--repeats", type=int, default=3, help="repetitions (medians are reported)")
    p.add_argument("--run-s", type=float, default=60.0, help="simulated seconds per run")
    p.add_argument("--sinks", default=",".join(SINKS), help=f"comma-separated, of {', '.join(SINKS + FOREGROUND)}")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--method", choices=METHODS, default="interleaved", help="how plain and recorded are timed")
    p.add_argument("--segments", type=int, default=12, help="slices of the interleaved method")
    args = p.parse_args(argv)
    result = run_benchmark(args.run_s, args.repeats, args.against, tuple(args.sinks.split(",")), args.quiet,
                           args.method, args.segments)  # fmt: skip
    print(json.dumps(result))
    return 0
