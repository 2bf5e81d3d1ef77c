"""asvsim.sim: the `Simulator` core and scenario loading.

    from asvsim.sim import Simulator, VesselSpec, load_scenario
    sim = Simulator.from_scenario("lake")          # or "port", "canal", "pcg_port", a file path
    sim.set_controls("Vessel1", thrust=[0.5, 0.5], angle=[0.5, 0.5])
    sim.step(100)                                   # 100 x physics_dt (0.01 s default)
    sim.vessel_state("Vessel1").eta_n

`Simulator` is the one-world case of the batched core `asvsim.sim.core.WorldCore` (the vector
environment runs the same core with N worlds). See `asvsim.sim.simulator` for the full API and
`asvsim.sim.scenario` for the scenario file format.
"""

from .core import WorldCore, WorldStatic
from .scenario import DisturbanceSpec, Scenario, VesselSpec, load_scenario, parse_scenario
from .sensor_protocol import Sensor, SimulatorView, StatefulSensor
from .simulator import SimSnapshot, Simulator
from .types import CollisionInfo, VesselState

__all__ = [
    "CollisionInfo",
    "DisturbanceSpec",
    "Scenario",
    "Sensor",
    "SimSnapshot",
    "Simulator",
    "SimulatorView",
    "StatefulSensor",
    "VesselSpec",
    "VesselState",
    "WorldCore",
    "WorldStatic",
    "load_scenario",
    "parse_scenario",
]
