"""Common part of the sensor classes: name, update period and the last output."""

from __future__ import annotations

from typing import Any, Generic, TypeVar

DataT = TypeVar("DataT")


class SensorBase(Generic[DataT]):
    """A sensor with a frozen config `cfg` (which has `name` and `update_period_s`) and `data`."""

    cfg: Any
    _data: DataT | None = None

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
