"""LiDAR / radar benchmark (issue 4): `python benchmarks/bench_sensors.py` or `asvsim bench sensors --json`."""

from __future__ import annotations

import json

from asvsim.cli.bench.sensors import run_benchmark

if __name__ == "__main__":
    print(json.dumps(run_benchmark(), indent=1))
