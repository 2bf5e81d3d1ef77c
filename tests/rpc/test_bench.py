"""`asvsim bench rpc` runs against a real server and reports its four figures (values are not asserted)."""

from __future__ import annotations

import math

from asvsim.cli.bench.rpc import run_benchmark


def test_rpc_benchmark_reports_its_figures():
    result = run_benchmark(seconds=0.2)
    assert list(result) == [
        "getVesselState_per_s",
        "getLidarData_450_per_s",
        "simGetImages_640x480_per_s",
        "p99_ms_3_clients",
    ]
    assert all(isinstance(v, float) and math.isfinite(v) and v > 0 for v in result.values())
