"""Encounter-v0 env-steps/s: one `EncounterEnv` against `EncounterVectorEnv` with N worlds in one core.

    PYTHONPATH=src python benchmarks/bench_encounter_env.py [--seconds S] [--rounds R] [--sizes 8,32]

Each round measures every configuration for S seconds in turn (single, then the vector sizes), so the
figures share the machine's load; the JSON printed last holds per configuration the best and median
env-steps/s over the rounds (an env step: one plan period, 5 control periods of the Mariner, 50 physics
steps; episodes autoreset, random actions from a seeded generator; the default suites trafficgen + imazu)
and the vector/single ratios of the medians.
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


def single_rate(seconds: float, seed: int) -> float:
    """Env-steps/s of one EncounterEnv (reset when an episode ends)."""
    env = EncounterEnv()
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        _o, _r, te, tr, _i = env.step(_actions(rng, 1)[0])
        n += 1
        if te or tr:
            env.reset()
    return n / (time.perf_counter() - t0)


def vector_rate(num_envs: int, seconds: float, seed: int) -> float:
    """Env-steps/s (sub-env steps: N per call) of EncounterVectorEnv(num_envs)."""
    venv = EncounterVectorEnv(num_envs)
    venv.reset(seed=seed)
    rng = np.random.default_rng(seed)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        venv.step(_actions(rng, num_envs))
        n += num_envs
    return n / (time.perf_counter() - t0)


def run_benchmark(seconds: float = 20.0, rounds: int = 3, sizes: tuple[int, ...] = (8, 32)) -> dict:
    rates: dict[str, list[float]] = {"single": [], **{f"vector_{n}": [] for n in sizes}}
    for r in range(rounds):
        rates["single"].append(single_rate(seconds, seed=r))
        for n in sizes:
            rates[f"vector_{n}"].append(vector_rate(n, seconds, seed=r))
        print(json.dumps({k: round(v[-1], 1) for k, v in rates.items()}), flush=True)
    out: dict = {"seconds_per_figure": seconds, "rounds": rounds}
    for k, v in rates.items():
        out[f"{k}_env_steps_per_s_best"] = round(max(v), 1)
        out[f"{k}_env_steps_per_s_median"] = round(float(np.median(v)), 1)
    single = float(np.median(rates["single"]))
    for n in sizes:
        out[f"vector_{n}_over_single"] = round(float(np.median(rates[f"vector_{n}"])) / single, 2)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--sizes", default="8,32")
    args = ap.parse_args()
    sizes = tuple(int(s) for s in args.sizes.split(","))
    print(json.dumps(run_benchmark(args.seconds, args.rounds, sizes)))


if __name__ == "__main__":
    main()
