"""ASVSim's PCG_port_demo flow over the RPC API: generate a port channel, add obstacles, set wind and
current, sail to the first goal gate.

    python examples/rpc_pcg_port_demo.py [--port 41451] [--seed 42] [--lockstep]

(The original passes six positional arguments to DisturbanceControls, which its own client
rejects; this script uses the four the API has.)
"""

from __future__ import annotations

import argparse
import math
import time

import asvsim.client as airsim


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=41451)
    parser.add_argument("--seed", type=int, default=-464588337)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--lockstep", action="store_true")
    args = parser.parse_args()

    client = airsim.VesselClient(port=args.port)
    client.confirmConnection()
    client.enableApiControl(True)
    print("generation active:", client.activateGeneration(False))
    print("terrain:", client.generatePortTerrain("port", args.seed, 10, -45.0, 45.0, 3000.0, 6000.0))
    client.simAddObstacle(airsim.Pose(), 500)  # a boat somewhere, 5 m/s
    client.simAddObstacle(airsim.Pose(airsim.Vector3r(-10265, -610, 250), airsim.Quaternionr()), 0, "buoy")
    client.setDisturbanceControls("", airsim.DisturbanceControls(100.0, 0.0, 0.2, math.pi / 2))

    goal, left, right = client.getGoal(airsim.Vector2r(0, 0), 1)
    print(
        f"goal 1 at ({goal['x_val']:.1f}, {goal['y_val']:.1f}) m, gate width "
        f"{math.hypot(left['x_val'] - right['x_val'], left['y_val'] - right['y_val']):.1f} m"
    )
    k_p = 1.0
    for k in range(int(round(args.seconds / 0.5))):
        state = client.getVesselState()
        p = state.kinematics_estimated.position
        _, _, yaw = airsim.to_eularian_angles(state.kinematics_estimated.orientation)
        goal, _, _ = client.getGoal(airsim.Vector2r(0, 0), 1)
        distance = math.hypot(goal["x_val"], goal["y_val"])
        if distance < 5.0:
            print(f"reached goal 1 after {k * 0.5:.1f} s")
            break
        bearing = math.atan2(goal["y_val"], goal["x_val"])
        error = math.remainder(bearing - yaw, 2 * math.pi)
        u = min(0.5, max(-0.5, k_p * error / math.pi))
        # stern (slot 0) and bow (slot 1) thrusters turned opposite ways turn the ferry
        client.setVesselControls("", airsim.VesselControls([0.8, 0.8], [0.5 + u, 0.5 - u]))
        if client.simGetCollisionInfo().has_collided:
            print("collision at", p)
        if args.lockstep:
            client.simContinueForTime(0.5)
        else:
            time.sleep(0.5)
    print("location [absolute, relative]:", client.getLocation(airsim.Vector2r(0, 0)))
    client.setVesselControls("", airsim.VesselControls(0, 0.5))


if __name__ == "__main__":
    main()
