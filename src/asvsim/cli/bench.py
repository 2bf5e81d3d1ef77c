"""`asvsim bench NAME`: performance measurements (never asserted in tests).

Each benchmark is a function returning a JSON-serialisable dict; packages register theirs in
`BENCHMARKS` (name -> "module:function", imported lazily).
"""

from __future__ import annotations

import argparse
import importlib
import json

BENCHMARKS: dict[str, str] = {
    "dynamics": "asvsim.cli.bench_dynamics:run_benchmark",
    "dwa": "asvsim.planning.bench:run_benchmark",
    "world": "asvsim.sim.bench:run_benchmark",
    "camera": "asvsim.datasets.bench:run_benchmark",
    "sensors": "asvsim.sensors.bench:run_benchmark",
    "rpc": "asvsim.rpc.bench:run_benchmark",
    "env": "asvsim.envs.bench:run_benchmark",
}


def _load(name: str):
    module, func = BENCHMARKS[name].split(":")
    return getattr(importlib.import_module(module), func)


def _bench(args: argparse.Namespace) -> int:
    if args.name not in BENCHMARKS:
        raise ValueError(f"unknown benchmark {args.name!r}; known: {', '.join(sorted(BENCHMARKS))}")
    result = _load(args.name)()
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key:>32}: {value}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add `asvsim bench`."""
    parser = subparsers.add_parser("bench", help="performance benchmarks (dynamics, dwa, ...)",
                                   description="Run one benchmark and print its figures (--json: one object).")
    parser.add_argument("name", help=f"benchmark name: {', '.join(sorted(BENCHMARKS))}")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.set_defaults(func=_bench)
