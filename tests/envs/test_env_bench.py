"""`asvsim bench env` reports both rates (values are measured, never asserted)."""

from __future__ import annotations

import json

from asvsim.cli.bench import BENCHMARKS
from asvsim.cli.bench.env import run_benchmark


def test_env_benchmark_keys():
    assert BENCHMARKS["env"] == "asvsim.cli.bench.env:run_benchmark"
    res = run_benchmark(seconds=0.2)
    json.dumps(res)
    assert set(res) >= {"single_env_steps_per_s", "vector_env_64_steps_per_s"}
    assert res["lidar_rays"] == 3600
    assert res["single_env_steps_per_s"] > 0 and res["vector_env_64_steps_per_s"] > 0
