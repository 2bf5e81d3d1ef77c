"""Encounter-v0 env-steps/s: one `EncounterEnv` against `EncounterVectorEnv` with N worlds in one core.

    PYTHONPATH=src python benchmarks/bench_encounter_env.py [--seconds S] [--slice T] [--sizes 8,32]

The configurations (one env; the vector env at each size) take turns of T seconds until each has run
S seconds, so they share the machine's load; the JSON printed holds per configuration env-steps per
wall-clock second and per CPU second of this process (the steadier figure on a shared machine) and the
vector/single ratios; also the largest batch stepping one physics step at a time (`_unfused`: the world
core before it fused guided ships' chunks for B > 1). An env step: one plan period, 5 control periods of
the Mariner, 50 physics steps; episodes autoreset; random actions from a seeded generator; the default
suites trafficgen + imazu.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from asvsim.envs.encounter import EncounterEnv
from asvsim.envs.encounter_vector import EncounterVectorEnv


def _actions(rng: np.random.Generator, n: int) -> np.ndarray:
    a = rng.uniform(-0.3, 0.3, (n, 2))
    a[:, 1] += 0.7
    return a.astype(np.float32)


class _Single:
    """One EncounterEnv (reset when an episode ends)."""

    def __init__(self, seed: int) -> None:
        self.env = EncounterEnv()
        self.env.reset(seed=seed)
        self.rng = np.random.default_rng(seed)

    def step(self) -> int:
        _o, _r, te, tr, _i = self.env.step(_actions(self.rng, 1)[0])
        if te or tr:
            self.env.reset()
        return 1


class _Vector:
    """EncounterVectorEnv(n) (same-step autoreset); a call is n env steps."""

    def __init__(self, n: int, seed: int, fused: bool = True) -> None:
        self.env = EncounterVectorEnv(n)
        if not fused:  # one physics step at a time: what the core did for B > 1 with guided ships before
            self.env.core.set_max_chunk(self.env.core.physics_dt)
        self.env.reset(seed=seed)
        self.rng = np.random.default_rng(seed)
        self.n = n

    def step(self) -> int:
        self.env.step(_actions(self.rng, self.n))
        return self.n


def run_benchmark(seconds: float = 60.0, slice_s: float = 2.0, sizes: tuple[int, ...] = (8, 32),
                  unfused: bool = True) -> dict:  # fmt: skip
    """Every configuration in turn for `slice_s` at a time until each had `seconds`; steps per wall and CPU s.

    `unfused`: also the largest batch stepping one physics step at a time (no fused guided chunks).
    """
    runs: dict[str, _Single | _Vector] = {"single": _Single(0), **{f"vector_{n}": _Vector(n, 0) for n in sizes}}
    if unfused:
        runs[f"vector_{sizes[-1]}_unfused"] = _Vector(sizes[-1], 0, fused=False)
    names = [k for k in runs if k != "single"]
    steps = dict.fromkeys(runs, 0)
    wall = dict.fromkeys(runs, 0.0)
    cpu = dict.fromkeys(runs, 0.0)
    while min(wall.values()) < seconds:
        for k, r in runs.items():
            w0, c0 = time.perf_counter(), time.process_time()
            while time.perf_counter() - w0 < slice_s:
                steps[k] += r.step()
            wall[k] += time.perf_counter() - w0
            cpu[k] += time.process_time() - c0
    out: dict = {"seconds_per_figure": seconds, "slice_s": slice_s}
    for k in runs:
        out[f"{k}_env_steps"] = steps[k]
        out[f"{k}_env_steps_per_wall_s"] = round(steps[k] / wall[k], 1)
        out[f"{k}_env_steps_per_cpu_s"] = round(steps[k] / cpu[k], 1)
    for k in names:
        for unit in ("wall", "cpu"):
            out[f"{k}_over_single_{unit}"] = round(
                out[f"{k}_env_steps_per_{unit}_s"] / out[f"single_env_steps_per_{unit}_s"], 2)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="measured seconds per configuration")
    ap.add_argument("--slice", type=float, default=2.0, help="seconds per turn of a configuration")
    ap.add_argument("--sizes", default="8,32")
    ap.add_argument("--no-unfused", action="store_true", help="skip the largest batch without fused chunks")
    args = ap.parse_args()
    sizes = tuple(int(s) for s in args.sizes.split(","))
    print(json.dumps(run_benchmark(args.seconds, args.slice, sizes, unfused=not args.no_unfused)))


if __name__ == "__main__":
    main()
