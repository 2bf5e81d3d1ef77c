"""Connection, vehicles and the methods of Unreal features asvsim has no counterpart for.

The methods of those features (weather, time of day, console) are checked and answered like the
original, changing nothing.
"""

from __future__ import annotations

from typing import Any

from asvsim.rpc.service.common import (
    MIN_CLIENT_VERSION,
    SERVER_VERSION,
    log,
    wire_arg,
)
from asvsim.rpc.service.core import ServiceCore


class SessionMethods(ServiceCore):
    """Connection, vehicles and the Unreal features asvsim has no counterpart for (changing nothing)."""

    def ping(self) -> bool:
        """True: the server answers."""
        return True

    def getServerVersion(self) -> int:  # noqa: N802 - RPC names are the original's
        """The server's API version (`SERVER_VERSION`)."""
        return SERVER_VERSION

    def getMinRequiredClientVersion(self) -> int:  # noqa: N802
        """The oldest client API version the server works with (`MIN_CLIENT_VERSION`)."""
        return MIN_CLIENT_VERSION

    def enableApiControl(self, is_enabled: Any, vehicle_name: Any) -> None:  # noqa: N802
        """Set the vessel's API-control flag (a recorded flag: controls are applied either way)."""
        flag = wire_arg("bool", is_enabled, "is_enabled")
        with self.lock:
            self._api_enabled[self._vehicle(vehicle_name)] = flag

    def isApiControlEnabled(self, vehicle_name: Any) -> bool:  # noqa: N802
        """The vessel's API-control flag as last set by enableApiControl (False at start)."""
        with self.lock:
            return self._api_enabled[self._vehicle(vehicle_name)]

    def armDisarm(self, arm: Any, vehicle_name: Any) -> bool:  # noqa: N802
        """Record the vessel's arm flag (it changes nothing else); True."""
        flag = wire_arg("bool", arm, "arm")
        with self.lock:
            self._armed[self._vehicle(vehicle_name)] = flag
        return True

    def listVehicles(self) -> list[str]:  # noqa: N802
        """The names of the simulated vessels."""
        return list(self.sim.vessel_names)

    def getSettingsString(self) -> str:  # noqa: N802
        """The settings.json text the service was built from."""
        return self.settings.text

    def simPrintLogMessage(self, message: Any, message_param: Any, severity: Any) -> None:  # noqa: N802
        """Log `message` and `message_param` at INFO level on the server (`severity` is only checked)."""
        log.info("client: %s %s", wire_arg("str", message, "message"), wire_arg("str", message_param, "message_param"))
        wire_arg("int", severity, "severity")

    def simEnableWeather(self, enable: Any) -> None:  # noqa: N802
        """Check `enable` and change nothing (asvsim has no Unreal weather)."""
        wire_arg("bool", enable, "enable")

    def simSetWeatherParameter(self, param: Any, val: Any) -> None:  # noqa: N802
        """Check `param` and `val` and change nothing (asvsim has no Unreal weather)."""
        wire_arg("int", param, "param")
        wire_arg("f32", val, "val")

    def simSetTimeOfDay(
        self,
        is_enabled: Any,
        start_datetime: Any,
        is_start_datetime_dst: Any,  # noqa: N802
        celestial_clock_speed: Any,
        update_interval_secs: Any,
        move_sun: Any,
    ) -> None:
        """Check `is_enabled` and `start_datetime` and change nothing (asvsim has no time of day)."""
        wire_arg("bool", is_enabled, "is_enabled")
        wire_arg("str", start_datetime, "start_datetime")

    def simRunConsoleCommand(self, command: Any) -> bool:  # noqa: N802
        """Unreal console commands do not exist here; nothing is run."""
        wire_arg("str", command, "command")
        return False
