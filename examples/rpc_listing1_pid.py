"""The paper's Listing 1 over the RPC API: a PID on the GNSS speed holds 1 knot (0.51 m/s).

Start a server first (`asvsim serve`), then run this script. As in ASVSim, the only asvsim-specific
line is the import (`import cosysairsim as airsim` in the original scripts).

    python examples/rpc_listing1_pid.py [--port 41451] [--seconds 60] [--lockstep]

With --lockstep the loop advances the simulation by exactly 0.1 s per iteration
(simContinueForTime) instead of sleeping 0.1 s of wall time.
"""

from __future__ import annotations

import argparse
import math
import time

import asvsim.client as airsim


class SimplePID:
    """PID controller (Kp, Ki, Kd) with a fixed sample time dt (s), output limited to [lo, hi] with
    conditional integration (no wind-up while the output is saturated)."""

    def __init__(self, kp: float, ki: float, kd: float, dt: float = 0.1, lo: float = 0.0, hi: float = 1.0) -> None:
        self.kp, self.ki, self.kd, self.dt = kp, ki, kd, dt
        self.lo, self.hi = lo, hi
        self.integral = 0.0
        self.previous: float | None = None

    def compute(self, setpoint: float, measured: float) -> float:
        error = setpoint - measured
        derivative = 0.0 if self.previous is None else (error - self.previous) / self.dt
        self.previous = error
        integral = self.integral + error * self.dt
        out = self.kp * error + self.ki * integral + self.kd * derivative
        if self.lo <= out <= self.hi or (out > self.hi and error < 0) or (out < self.lo and error > 0):
            self.integral = integral
        return min(self.hi, max(self.lo, out))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=41451)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--lockstep", action="store_true")
    args = parser.parse_args()

    client = airsim.VesselClient(port=args.port)
    client.confirmConnection()
    client.getLidarData("Lidar1", "")  # Listing 1 reads a point cloud first
    pid = SimplePID(1.5, 1.0, 0.2)
    desired_speed = 0.51  # m/s, 1 knot
    last: list[float] = []
    for k in range(int(round(args.seconds / 0.1))):
        gnss = client.getGpsData("Gps", "").gnss
        v = gnss.velocity
        speed = math.sqrt(v.x_val**2 + v.y_val**2)
        thrust = pid.compute(desired_speed, speed)
        client.setVesselControls("", airsim.VesselControls(thrust, 0.5))
        if k % 50 == 0:
            print(f"t={k * 0.1:5.1f} s  speed={speed:.3f} m/s  thrust={thrust:.3f}")
        if args.lockstep:
            client.simContinueForTime(0.1)
        else:
            time.sleep(0.1)
        if k * 0.1 >= args.seconds - 20.0:
            last.append(speed)
    print(f"mean speed over the last 20 s {sum(last) / len(last):.3f} m/s (target {desired_speed} m/s)")


if __name__ == "__main__":
    main()
