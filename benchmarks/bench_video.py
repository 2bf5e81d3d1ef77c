"""Video benchmark: `python benchmarks/bench_video.py` (composite + H.264 of 1280 x 720 frames)."""

from __future__ import annotations

import json

from asvsim.cli.bench.video import run_benchmark

if __name__ == "__main__":
    print(json.dumps(run_benchmark()))
