"""Dynamics throughput: RK4 vessel-steps per second on one core (MilliAmpere, paper mode)."""

from __future__ import annotations

import platform
import time

import numpy as np

from asvsim.dynamics import CALM, VesselDynamics


def _rate(dyn: VesselDynamics, n: int, nsteps_per_call: int, min_time_s: float = 1.0) -> float:
    x = dyn.initial_state(n, nu_b=np.array([1.0, 0.0, 0.0]))
    thrust = np.tile([0.8, 0.8], (n, 1))
    angle = np.tile([0.55, 0.5], (n, 1))
    x = dyn.step(x, thrust, angle, CALM, dt=0.01, nsteps=2)  # compile / warm up
    calls, start = 0, time.perf_counter()
    while True:
        x = dyn.step(x, thrust, angle, CALM, dt=0.01, nsteps=nsteps_per_call)
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_time_s:
            return calls * nsteps_per_call * n / elapsed


def run_benchmark() -> dict:
    """{"steps_per_s_batch_1", "steps_per_s_batch_64", "steps_per_s_batch_4096", ...}.

    batch_1 is one `step()` call per physics step (Python call overhead included), as a simulator
    loop uses it; batch_1_fused advances 1000 steps per call inside the compiled loop.
    """
    from asvsim.vessels import get_vessel

    dyn = VesselDynamics(get_vessel("milliampere"), mode="paper", integrator="rk4")
    return {
        "steps_per_s_batch_1": round(_rate(dyn, 1, 1)),
        "steps_per_s_batch_1_fused": round(_rate(dyn, 1, 1000)),
        "steps_per_s_batch_64": round(_rate(dyn, 64, 10)),
        "steps_per_s_batch_4096": round(_rate(dyn, 4096, 1)),
        "integrator": "rk4",
        "vessel": "milliampere",
        "machine": f"{platform.processor() or platform.machine()}, python {platform.python_version()}, one core",
    }
