"""What a sensor must be for `Simulator.attach_sensor`, and what it may read of the simulator.

`asvsim.sensors` sits below `asvsim.sim` and cannot import it: its sensors satisfy these protocols
structurally (no base class needed). The simulator only ever calls the `Sensor` members; a sensor
reads the world through the `SimulatorView` passed to `update` and nothing else.

A sensor must implement (`Sensor`):
    name: str                       unique per vessel
    update_period_s: float          seconds between updates, >= 0 (0 = after every physics step)
    update(sim, vessel_name, t)     measure vessel `vessel_name` at simulation time t (s); `sim` is a
                                    `SimulatorView` (the simulator itself)
    reset()                         forget outputs and internal state (called by `Simulator.reset`)
and, to take part in `Simulator.snapshot` / `restore` (`StatefulSensor`):
    get_state() -> object           everything that changes while it runs (RNG state included)
    set_state(state)                return to a `get_state` copy
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    from asvsim.dynamics.params import VesselParams
    from asvsim.sim.scenario import DisturbanceSpec
    from asvsim.sim.types import VesselState
    from asvsim.world.scene import Scene, SceneObject, TriangleMesh


class SimulatorView(Protocol):
    """The part of `Simulator` a sensor may read (all world NED, SI units)."""

    @property
    def scene(self) -> Scene:
        """The static world."""
        ...

    @property
    def time_s(self) -> float:
        """Simulation time, s."""
        ...

    @property
    def vessel_names(self) -> tuple[str, ...]:
        """Vessel names in scenario order."""
        ...

    def vessel_state(self, name: str) -> VesselState:
        """Ground truth of one vessel now."""
        ...

    def vessel_params(self, name: str) -> VesselParams:
        """The vessel's model parameters."""
        ...

    def air_draft(self, name: str) -> float:
        """Hull height above the water, m."""
        ...

    def disturbances(self, name: str) -> DisturbanceSpec:
        """Current and wind acting on a vessel."""
        ...

    def all_objects(self) -> tuple[SceneObject, ...]:
        """Static objects then vessels and traffic at their current poses."""
        ...

    def dynamic_meshes(self, exclude: str | Sequence[str] | None = None) -> TriangleMesh:
        """Meshes of vessels and traffic now (object_index into `all_objects()`)."""
        ...


@runtime_checkable
class Sensor(Protocol):
    """What the simulator needs of a sensor (implementations live in `asvsim.sensors`)."""

    @property
    def name(self) -> str:
        """Unique per vessel."""
        ...

    @property
    def update_period_s(self) -> float:
        """Seconds between updates (0 = every physics step)."""
        ...

    def update(self, sim: SimulatorView, vessel_name: str, t: float) -> None:
        """Take a measurement of vessel `vessel_name` at simulation time t (s)."""
        ...

    def reset(self) -> None:
        """Forget outputs and internal state (on `Simulator.reset`)."""
        ...


@runtime_checkable
class StatefulSensor(Sensor, Protocol):
    """A sensor whose internal state `Simulator.snapshot` / `restore` carry."""

    def get_state(self) -> Any:
        """Copy of everything that changes while the sensor runs."""
        ...

    def set_state(self, state: Any) -> None:
        """Return to a `get_state` copy."""
        ...
