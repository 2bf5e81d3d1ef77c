"""ASVSim's hello_vessel flow over the RPC API: connect, take control, drive, turn, reset.

python examples/rpc_hello_vessel.py [--port 41451] [--lockstep]
"""

from __future__ import annotations

import argparse
import math
import time

import asvsim.client as airsim


def advance(client: airsim.VesselClient, seconds: float, lockstep: bool) -> None:
    if lockstep:
        client.simContinueForTime(seconds)
    else:
        time.sleep(seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=41451)
    parser.add_argument("--lockstep", action="store_true")
    args = parser.parse_args()

    client = airsim.VesselClient(port=args.port)
    client.confirmConnection()
    client.enableApiControl(True)
    print("API control enabled:", client.isApiControlEnabled())
    state = client.getVesselState()
    print("start position:", state.kinematics_estimated.position)

    client.setVesselControls("", airsim.VesselControls(0.7, 0.5))  # straight ahead
    advance(client, 10.0, args.lockstep)
    state = client.getVesselState()
    print(f"after 10 s straight: speed {state.speed:.2f} m/s, x {state.kinematics_estimated.position.x_val:.1f} m")

    # MilliAmpere: azimuth thrusters at the stern (slot 0) and the bow (slot 1); the same angle on both
    # crabs sideways, opposite angles turn
    client.setVesselControls("", airsim.VesselControls([0.7, 0.7], [0.6, 0.4]))  # turn to starboard
    advance(client, 10.0, args.lockstep)
    state = client.getVesselState()
    _, _, yaw = airsim.to_eularian_angles(state.kinematics_estimated.orientation)
    print(f"after 10 s turning: heading {math.degrees(yaw):.1f} deg")

    collision = client.simGetCollisionInfo()
    print("collided:", collision.has_collided, collision.object_name)
    client.setVesselControls("", airsim.VesselControls(0, 0.5))
    client.reset()
    client.setVesselControls("", airsim.VesselControls(0, 0.5))
    print("after reset:", client.getVesselState().kinematics_estimated.position)


if __name__ == "__main__":
    main()
