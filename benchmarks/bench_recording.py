"""Recording overhead benchmark: `python benchmarks/bench_recording.py [--against OLD/src]`.

See `asvsim.cli.bench.recording` for what is measured (wall and CPU time of a plain and a recorded
run, back to back).

`--work` measures instead the recording work itself, which a shared machine's load moves much less:
one recorded 60 s port run per sink with the sinks writing on the recording thread
(`RunRecorder(background=False)`); the CPU time of that thread spent in `RunRecorder.capture`
(sampling and every sink's `write`, plus `close`) over its CPU time spent in `Simulator.step`, timed
sample by sample so that both see the same load, and the CPU of the process's other threads
(compression and encoding threads of the libraries) over the same. Fresh processes, old
(`--against`) and new alternating; medians over `--repeats`.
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
from typing import Any

SINKS = ("mcap", "rrd", "none")


def _sinks(name: str, sim: Any, folder: str, k: int) -> list[Any]:
    if name == "mcap":
        from asvsim.viz.mcap_sink import McapSink

        return [McapSink(sim.scene, os.path.join(folder, f"{k}.mcap"))]
    if name == "rrd":
        from asvsim.viz.rerun_sink import RerunSink

        return [RerunSink(sim.scene, save_path=os.path.join(folder, f"{k}.rrd"))]
    return []


def work_run(name: str, run_s: float, folder: str, k: int) -> dict[str, float]:
    """One recorded run into sink `name`: thread CPU of the sim steps, of the recording, of other threads."""
    from asvsim.cli.bench.video import port_sim
    from asvsim.viz.recorder import RunRecorder

    sim = port_sim()
    p0, th0 = time.process_time(), time.thread_time()
    rec_s = sim_s = 0.0
    t = time.thread_time()
    rec = RunRecorder(sim, _sinks(name, sim, folder, k), rate_hz=10.0, background=False)
    rec.capture()
    rec_s += time.thread_time() - t
    while sim.time_s < run_s - 1e-9:
        t = time.thread_time()
        sim.step(rec.steps_to_next_frame())
        t1 = time.thread_time()
        rec.capture()
        t2 = time.thread_time()
        sim_s += t1 - t
        rec_s += t2 - t1
    t = time.thread_time()
    rec.close()
    rec_s += time.thread_time() - t
    others = (time.process_time() - p0) - (time.thread_time() - th0)
    return {f"{name}_work": rec_s / sim_s, f"{name}_other_threads": max(0.0, others) / sim_s,
            f"{name}_sim_cpu_s": sim_s}  # fmt: skip


def work_repetition(run_s: float, sinks: tuple[str, ...]) -> dict[str, float]:
    """Warm-up runs (compiled kernels, imports), then one measured run per sink."""
    out: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for k, name in enumerate(sinks):
            work_run(name, 1.0, tmp, 100 + k)
        for k, name in enumerate(sinks):
            out |= work_run(name, run_s, tmp, k)
    return out


def _child(src: str | None, run_s: float, sinks: tuple[str, ...]) -> dict[str, float]:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    code = (f"import json, runpy; m = runpy.run_path({os.path.abspath(__file__)!r}); "
            f"print(json.dumps(m['work_repetition']({run_s!r}, {tuple(sinks)!r})))")  # fmt: skip
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError(f"benchmark child failed ({src or 'this tree'}):\n{res.stderr[-2000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def work_benchmark(run_s: float, repeats: int, against: str | None, sinks: tuple[str, ...]) -> dict[str, Any]:
    """Medians of the recording work ratios, old (`against`) and new side by side."""
    if not (isinstance(repeats, int) and repeats >= 1):
        raise ValueError(f"repeats: must be an integer >= 1, got {repeats!r}")
    bad = [s for s in sinks if s not in SINKS]
    if bad:
        raise ValueError(f"sinks: unknown {bad}; known: {list(SINKS)}")
    trees = [("new_", None)] if against is None else [("old_", against), ("new_", None)]
    reps: dict[str, list[dict[str, float]]] = {p: [] for p, _ in trees}
    for _ in range(repeats):
        for prefix, src in trees:
            reps[prefix].append(_child(src, run_s, sinks))
    out: dict[str, Any] = {"run_s": run_s, "repeats": repeats, "rate_hz": 10.0, "measure": "work"}
    for prefix, _ in trees:
        for key in reps[prefix][0]:
            vals = [r[key] for r in reps[prefix]]
            out[f"{prefix}{key}"] = round(statistics.median(vals), 4)
            out[f"{prefix}{key}_range"] = [round(min(vals), 4), round(max(vals), 4)]
    return out


def main(argv: list[str] | None = None) -> int:
    """`--work` runs the recording-work measurement here; anything else goes to `asvsim bench recording`."""
    args = list(sys.argv[1:] if argv is None else argv)
    if "--work" not in args:
        from asvsim.cli.bench.recording import main as overhead_main

        return overhead_main(args)
    args.remove("--work")
    p = argparse.ArgumentParser(description="recording work per simulated CPU second")
    p.add_argument("--against", help="another source tree (its `src` folder) measured alongside, as old_*")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--run-s", type=float, default=60.0)
    p.add_argument("--sinks", default=",".join(SINKS))
    p.add_argument("--quiet", action="store_true", help="accepted for symmetry (no progress bar here)")
    a = p.parse_args(args)
    print(json.dumps(work_benchmark(a.run_s, a.repeats, a.against, tuple(a.sinks.split(",")))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
