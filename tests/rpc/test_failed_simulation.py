"""A server whose simulation failed says so to every client (issue 13 §2)."""

from __future__ import annotations

import pytest

import asvsim.client as airsim


def test_server_reports_a_failed_simulation_to_every_client(served_factory):
    served = served_factory(physics_dt=0.1)  # 1e7 N on a 5 m boat at 0.1 s steps: RK4 diverges
    a = airsim.VesselClient(port=served.address[1], timeout_value=30)
    b = airsim.VesselClient(port=served.address[1], timeout_value=30)
    a.setDisturbanceControls("", airsim.DisturbanceControls(1e7, 0.0, 0.0, 0.0))
    with pytest.raises(airsim.RpcError, match="the simulation failed at t = .* became non-finite"):
        a.simContinueForTime(5.0)
    for client in (a, b):
        with pytest.raises(airsim.RpcError, match="the simulation failed"):
            client.getVesselState("Drone1")
