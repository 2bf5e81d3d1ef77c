"""Camera / dataset benchmark: `python benchmarks/bench_camera.py` (same as `asvsim bench camera`)."""

from __future__ import annotations

import json

from asvsim.cli.bench.camera import run_benchmark

if __name__ == "__main__":
    print(json.dumps(run_benchmark()))
