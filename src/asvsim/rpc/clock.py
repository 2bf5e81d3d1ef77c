"""The server's clock: physics on its own thread in (scaled) real time, pause, and exact stepping.

* ``realtime``: a physics thread advances the simulation by fixed steps of ``dt`` so that simulated
  time follows wall time × ``clock_speed`` (AirSim's ClockSpeed). When the machine cannot keep up,
  the clock runs as fast as it can and drops the backlog rather than stalling the server.
* ``lockstep``: the simulation starts paused and advances only when asked
  (`continue_for_steps`, i.e. simContinueForTime / simContinueForFrames); simPause(False) lets it
  run in real time until paused again.

Stepping is exact in simulated time: ``continue_for_steps(n)`` runs exactly ``n`` physics steps
before it returns, then leaves the simulation paused (AirSim's semantics of continueForTime).
Every step runs under the server's simulation lock, in batches, so RPC handlers interleave.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Callable
from typing import Literal

log = logging.getLogger("asvsim.rpc")

ClockMode = Literal["realtime", "lockstep"]
CLOCK_MODES = ("realtime", "lockstep")


class SimClock:
    """Drives `step_fn(n)` (advance n physics steps of `dt` seconds) under `lock`.

    Args:
        step_fn: advances the simulation by n fixed steps.
        dt: physics step, seconds (> 0).
        lock: the lock that guards the simulation (shared with the RPC handlers).
        mode: "realtime" or "lockstep".
        clock_speed: simulated seconds per wall second in real time (> 0).
        max_batch: most steps run under one hold of the lock.
    """

    def __init__(
        self,
        step_fn: Callable[[int], None],
        dt: float,
        lock: threading.RLock,
        *,
        mode: ClockMode = "realtime",
        clock_speed: float = 1.0,
        max_batch: int = 200,
    ) -> None:
        if mode not in CLOCK_MODES:
            raise ValueError(f"clock mode must be one of {', '.join(CLOCK_MODES)}, got {mode!r}")
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number > 0 s, got {dt!r}")
        if not (math.isfinite(clock_speed) and clock_speed > 0):
            raise ValueError(f"clock_speed must be a finite number > 0, got {clock_speed!r}")
        self._step_fn = step_fn
        self.dt = float(dt)
        self.lock = lock
        self.mode: ClockMode = mode
        self.clock_speed = float(clock_speed)
        self.max_batch = int(max_batch)
        self.steps = 0
        self._paused = mode == "lockstep"
        self._anchor_wall = time.monotonic()
        self._anchor_steps = 0
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._thread: threading.Thread | None = None
        self.lagging = False

    # ---- control ---------------------------------------------------------------------------

    @property
    def paused(self) -> bool:
        """True while the physics thread does not advance time."""
        return self._paused

    def pause(self, is_paused: bool) -> None:
        """Pause or resume real-time stepping (resuming re-anchors wall time)."""
        with self.lock:
            if not is_paused and self._paused:
                self._anchor_wall = time.monotonic()
                self._anchor_steps = self.steps
            self._paused = bool(is_paused)
        self._wake.set()

    def continue_for_steps(self, n: int) -> None:
        """Run exactly `n` physics steps now, then stay paused."""
        if n < 0:
            raise ValueError(f"number of steps must be >= 0, got {n}")
        with self.lock:
            self._paused = True
        done = 0
        while done < n:
            k = min(n - done, 10 * self.max_batch)
            with self.lock:
                self._step_fn(k)
                self.steps += k
            done += k

    def steps_for(self, seconds: float) -> int:
        """Physics steps that make up `seconds` of simulated time (rounded to the nearest step)."""
        if not (math.isfinite(seconds) and seconds >= 0):
            raise ValueError(f"seconds must be a finite number >= 0, got {seconds!r}")
        return int(round(seconds / self.dt))

    def reanchor(self) -> None:
        """Restart the real-time reference (after a reset)."""
        with self.lock:
            self._anchor_wall = time.monotonic()
            self._anchor_steps = self.steps

    # ---- thread ----------------------------------------------------------------------------

    def start(self) -> None:
        """Start the physics thread."""
        if self._thread is None:
            self.reanchor()
            self._thread = threading.Thread(target=self._run, name="asvsim-physics", daemon=True)
            self._thread.start()

    def stop(self) -> None:
        """Stop the physics thread."""
        self._stop.set()
        self._wake.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._thread = None

    def _run(self) -> None:
        wall_per_step = self.dt / self.clock_speed
        while not self._stop.is_set():
            if self._paused:
                self._wake.wait(0.05)
                self._wake.clear()
                continue
            with self.lock:
                if self._paused:
                    continue
                now = time.monotonic()
                target = self._anchor_steps + int((now - self._anchor_wall) / wall_per_step)
                behind = target - self.steps
                if behind > 0:
                    n = min(behind, self.max_batch)
                    try:
                        self._step_fn(n)
                    except Exception:  # noqa: BLE001 - the step function has recorded and logged the failure
                        self._paused = True
                        return
                    self.steps += n
                    backlog = target - self.steps
                    if backlog * wall_per_step > 1.0:  # more than a second behind: drop it
                        if not self.lagging:
                            log.warning(
                                "physics cannot keep up with ClockSpeed %g; running as fast as it can", self.clock_speed
                            )
                        self.lagging = True
                        self._anchor_wall = time.monotonic()
                        self._anchor_steps = self.steps
                    wait = 0.0  # yield the lock to waiting RPC handlers, then go on
                else:
                    wait = self._anchor_wall + (self.steps + 1 - self._anchor_steps) * wall_per_step - now
            time.sleep(min(max(wait, 0.0), 0.05))
