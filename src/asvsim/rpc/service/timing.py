"""Simulated time: reset, pause and the lockstep advances (the clock itself is `asvsim.rpc.clock`)."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from asvsim.rpc.service.common import (
    wire_arg,
)
from asvsim.rpc.service.core import ServiceCore


class TimeMethods(ServiceCore):
    """Simulated time: reset, pause and the lockstep advances (the clock itself is `asvsim.rpc.clock`)."""

    def reset(self) -> None:
        """Restart the simulation at t = 0 (stamps stay monotonic); added obstacles stay where they are."""
        with self.lock:
            kept = {}
            if self.config.mode == "asvsim":  # the original keeps the last controls over a reset
                kept = {
                    n: (s.thrust_cmd, s.angle_cmd) for n in self.sim.vessel_names for s in [self.sim.vessel_state(n)]
                }
            t = self.sim.time_s
            # added obstacles are not reset (spawned actors stay in the original): they go on from
            # where they are now
            self._obstacles = [replace(o, eta0_n=o.pose_at(t), t0_s=0.0) for o in self._obstacles]
            self._time_base_ns += int(round(t * 1e9))
            self.sim.reset()
            for n, (th, an) in kept.items():
                self.sim.set_controls(n, th, an)
            if self._obstacles:
                self._install_obstacles()
            self._scan_lidars(self.sim)
            self.clock.reanchor()

    def simPause(self, is_paused: Any) -> None:  # noqa: N802
        """Pause (True) or resume (False) real-time stepping of the simulated clock."""
        self.clock.pause(wire_arg("bool", is_paused, "is_paused"))

    def simIsPaused(self) -> bool:  # noqa: N802
        """True while the simulated clock does not advance."""
        return self.clock.paused

    def simContinueForTime(self, seconds: Any) -> None:  # noqa: N802
        """Run `seconds` (s, in [0, 86400], rounded to whole physics steps) of sim time now, then stay paused."""
        s = wire_arg("f64", seconds, "seconds")
        if not (math.isfinite(s) and 0 <= s <= 86400.0):
            raise ValueError(f"seconds must be a finite number in [0, 86400], got {s!r}")
        self.clock.continue_for_steps(self.clock.steps_for(s))

    def simContinueForFrames(self, frames: Any) -> None:  # noqa: N802
        """Run `frames` physics steps (in [0, 10000000]) now, then stay paused."""
        n = wire_arg("int", frames, "frames")
        if not 0 <= n <= 10_000_000:
            raise ValueError(f"frames must be an integer in [0, 10000000] (one frame = one physics step), got {n}")
        self.clock.continue_for_steps(n)
