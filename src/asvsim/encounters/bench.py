"""The encounter benchmark: every case x seed x planner, in worker processes or on Ray, one table.

    rows = run_bench(["imazu", "trafficgen"], ["dwa", "sbmpc"], seeds=10, workers=2)
    table = summarise(rows)             # per planner: runs, collisions, near misses, min CPA, rule score
    write_tables(rows, table, "out/encounters")   # runs.csv, runs.json, summary.json, summary.md, plots

A run is `harness.run_case(case, planner, seed)` with seeds 0..K-1; each is independent and
deterministic, so the rows (sorted by suite, case, planner, seed) are the same for any worker count
and on Ray. `workers=1` runs in this process.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from asvsim.encounters.harness import run_case
from asvsim.encounters.radar_targets import check_target_source
from asvsim.encounters.suites import get_suite
from asvsim.planning.colav import PLANNERS

SUITES = ("trafficgen", "imazu", "channel", "random")
#: the columns of runs.csv, in order (rule scores follow as rule_* columns).
RUN_COLUMNS = ("suite", "case", "planner", "seed", "own_vessel", "collision", "near_miss", "min_cpa_m",
               "mean_rule_score", "path_length_m", "duration_s", "reached_goal", "wall_s")  # fmt: skip


def bench_jobs(suites: Sequence[str], planners: Sequence[str], seeds: int) -> list[tuple[str, int, str, int]]:
    """(suite, case index, planner, seed) of every run, in table order; ValueError naming a bad argument."""
    for s in suites:
        if s not in SUITES:
            raise ValueError(f"--suite: each must be one of {', '.join(SUITES)}; got {s!r}")
    for p in planners:
        if p not in PLANNERS:
            raise ValueError(f"--planners: each must be one of {', '.join(PLANNERS)}; got {p!r}")
    if isinstance(seeds, bool) or not isinstance(seeds, int) or not 1 <= seeds <= 1000:
        raise ValueError(f"--seeds must be an integer in [1, 1000], got {seeds!r}")
    if not suites or not planners:
        raise ValueError("--suite and --planners: name at least one each")
    return [(s, c.index, p, k) for s in suites for c in get_suite(s) for p in planners for k in range(seeds)]


def run_job(
    job: tuple[str, int, str, int], own_vessel: str | None = None, targets_from: str = "truth"
) -> dict[str, Any]:
    """One run as a table row (JSON-friendly); `targets_from` as `harness.run_case`."""
    suite, index, planner, seed = job
    case = next(c for c in get_suite(suite) if c.index == index)
    if own_vessel is not None:
        from asvsim.encounters.scaling import scale_case

        case = scale_case(case, own_vessel)
    res = run_case(case, planner, seed, keep_trajectory=False, targets_from=targets_from)
    row = {"suite": suite, **res.summary()}
    row["min_cpa_m"] = None if not math.isfinite(res.min_cpa_m) else row["min_cpa_m"]
    return row


def _run_job_star(args: tuple[tuple[str, int, str, int], str | None, str]) -> dict[str, Any]:
    return run_job(*args)


def run_bench(
    suites: Sequence[str],
    planners: Sequence[str],
    seeds: int,
    *,
    workers: int = 1,
    ray_address: str | None = None,
    own_vessel: str | None = None,
    progress: Callable[[int], None] | None = None,
    targets_from: str = "truth",
) -> list[dict[str, Any]]:
    """Every run's row, in table order (see the module docstring); `targets_from`: "truth" or "radar"."""
    jobs = bench_jobs(suites, planners, seeds)
    check_target_source(targets_from)
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= 256:
        raise ValueError(f"--workers must be an integer in [1, 256], got {workers!r}")
    tick = progress or (lambda n: None)
    args = [(j, own_vessel, targets_from) for j in jobs]
    if ray_address is not None:
        from asvsim.datasets.workers import connect_ray

        connect_ray(ray_address)
        import ray

        task = ray.remote(_run_job_star)
        refs = [task.remote(a) for a in args]
        rows: list[dict[str, Any]] = []
        for r in refs:
            rows.append(ray.get(r))
            tick(1)
        return rows
    if workers == 1:
        out = []
        for a in args:
            out.append(_run_job_star(a))
            tick(1)
        return out
    with ProcessPoolExecutor(workers) as pool:
        out = []
        for row in pool.map(_run_job_star, args, chunksize=1):
            out.append(row)
            tick(1)
        return out


def summarise(rows: Sequence[dict[str, Any]], wall_s: float | None = None) -> dict[str, dict[str, Any]]:
    """Per planner: runs, collisions, near_misses, min_cpa_m (over all runs), mean_rule_score, wall_s."""
    out: dict[str, dict[str, Any]] = {}
    for p in dict.fromkeys(r["planner"] for r in rows):
        mine = [r for r in rows if r["planner"] == p]
        cpas = [r["min_cpa_m"] for r in mine if r["min_cpa_m"] is not None]
        out[p] = {
            "runs": len(mine),
            "collisions": sum(bool(r["collision"]) for r in mine),
            "near_misses": sum(bool(r["near_miss"]) for r in mine),
            "min_cpa_m": round(min(cpas), 3) if cpas else None,
            "mean_rule_score": round(sum(r["mean_rule_score"] for r in mine) / len(mine), 4),
            "reached_goal": sum(bool(r["reached_goal"]) for r in mine),
            "wall_s": round(sum(r["wall_s"] for r in mine), 2) if wall_s is None else round(wall_s, 2),
        }
    return out


def write_tables(
    rows: Sequence[dict[str, Any]], summary: dict[str, dict[str, Any]], out_dir: str | os.PathLike
) -> list[Path]:
    """runs.csv, runs.json, summary.json, summary.md and summary.png in out_dir; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rules = sorted({k for r in rows for k in r["rule_scores"]})
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([*RUN_COLUMNS, *rules])
        for r in rows:
            w.writerow([r.get(c) for c in RUN_COLUMNS] + [r["rule_scores"].get(k, "") for k in rules])
    (out / "runs.json").write_text(json.dumps(list(rows), indent=1))
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    lines = ["| planner | runs | collisions | near misses | min CPA (m) | mean rule score | reached goal | wall (s) |",
             "|---|---|---|---|---|---|---|---|"]
    for p, s in summary.items():
        lines.append(f"| {p} | {s['runs']} | {s['collisions']} | {s['near_misses']} | {s['min_cpa_m']} | "
                     f"{s['mean_rule_score']:.3f} | {s['reached_goal']} | {s['wall_s']} |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    paths = [out / n for n in ("runs.csv", "runs.json", "summary.json", "summary.md")]
    paths.append(plot_summary(rows, out / "summary.png"))
    return paths


def plot_summary(rows: Sequence[dict[str, Any]], path: Path) -> Path:
    """Per planner: the distribution of min CPA (box) and of the mean rule score (box), one figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    planners = list(dict.fromkeys(r["planner"] for r in rows))
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    cpa = [[r["min_cpa_m"] for r in rows if r["planner"] == p and r["min_cpa_m"] is not None] for p in planners]
    score = [[r["mean_rule_score"] for r in rows if r["planner"] == p] for p in planners]
    a.boxplot(cpa, tick_labels=planners)
    a.set_yscale("log")
    a.set_ylabel("min range to a target (m)")
    a.set_title("closest approach per run")
    b.boxplot(score, tick_labels=planners)
    b.set_ylim(0, 1.05)
    b.set_ylabel("mean rule score")
    b.set_title("COLREG rule score per run")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def timed_bench(*args: Any, **kwargs: Any) -> tuple[list[dict[str, Any]], float]:
    """`run_bench` and its wall time, s."""
    t0 = time.perf_counter()
    rows = run_bench(*args, **kwargs)
    return rows, time.perf_counter() - t0
