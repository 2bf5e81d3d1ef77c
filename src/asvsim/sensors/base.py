"""Common part of the sensor classes: name, update period and the last output."""

from __future__ import annotations

import copy
from typing import Any, Generic, TypeVar

import numpy as np

DataT = TypeVar("DataT")


class SensorBase(Generic[DataT]):
    """A sensor with a frozen config `cfg` (which has `name` and `update_period_s`) and `data`."""

    cfg: Any
    _data: DataT | None = None
    #: The sensor's generator (noise, clutter), None for a noise-free sensor.
    rng: np.random.Generator | None = None
    #: Attributes that change while the sensor runs (besides `rng` and `_data`); `get_state` copies them.
    _state_attrs: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        """Sensor name (unique per vessel)."""
        return self.cfg.name

    @property
    def update_period_s(self) -> float:
        """Seconds between updates."""
        return float(self.cfg.update_period_s)

    @property
    def data(self) -> DataT | None:
        """The last output, or None before the first update."""
        return self._data

    def reset(self) -> None:
        """Forget the last output."""
        self._data = None

    def get_state(self) -> dict[str, Any]:
        """Copy of everything that changes while the sensor runs (the generator's state included)."""
        state = {k: copy.deepcopy(getattr(self, k)) for k in ("_data", *self._state_attrs) if hasattr(self, k)}
        rng = getattr(self, "rng", None)
        if isinstance(rng, np.random.Generator):
            state["rng"] = copy.deepcopy(rng.bit_generator.state)
        return state

    def set_state(self, state: dict[str, Any]) -> None:
        """Return to a `get_state` copy; the sensor then repeats its outputs exactly."""
        for k, v in state.items():
            if k == "rng":
                if self.rng is None:
                    raise ValueError(f"sensor {self.name}: the state holds a generator but the sensor has none")
                self.rng.bit_generator.state = copy.deepcopy(v)
            else:
                setattr(self, k, copy.deepcopy(v))
