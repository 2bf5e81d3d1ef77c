"""`ShipTrack`: the state of one ship as the rule monitor and reactive ships see it (world NED, SI)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from asvsim.colreg._checks import finite_array, finite_float


@dataclass(frozen=True)
class ShipTrack:
    """One ship at one instant (AIS-like).

    Attributes:
        x_n, y_n: position, m, world NED (x north, y east).
        psi: heading, rad clockwise from north (gives the bearings a lookout sees).
        sog: speed over ground, m/s, >= 0 (a caller with only surge speed u passes sog=u, cog=psi).
        cog: course over ground, rad clockwise from north (gives CPA / TCPA and course changes).
        length_m: length overall, m, > 0 (scales the distances, `ColregParams.for_pair`).
    """

    x_n: float
    y_n: float
    psi: float
    sog: float
    cog: float
    length_m: float

    def __post_init__(self) -> None:
        for name in ("x_n", "y_n", "psi", "cog"):
            object.__setattr__(self, name, finite_float(getattr(self, name), name))
        object.__setattr__(self, "sog", finite_float(self.sog, "sog", minimum=0.0))
        object.__setattr__(self, "length_m", finite_float(self.length_m, "length_m", positive=True))

    @classmethod
    def trusted(cls, x_n: float, y_n: float, psi: float, sog: float, cog: float, length_m: float) -> ShipTrack:
        """A ShipTrack from values already known to be valid floats (a world core's own state), unchecked.

        For the per-step paths (the encounter harness reads every ship every control period); anything
        from a user goes through the checked constructor.
        """
        track = object.__new__(cls)
        for name, value in (("x_n", x_n), ("y_n", y_n), ("psi", psi), ("sog", sog), ("cog", cog),
                            ("length_m", length_m)):  # fmt: skip
            object.__setattr__(track, name, value)
        return track

    @property
    def position(self) -> NDArray[np.float64]:
        """[x_n, y_n], m, world NED."""
        return np.array([self.x_n, self.y_n])

    @property
    def velocity(self) -> NDArray[np.float64]:
        """Velocity over ground [v_n, v_e], m/s."""
        return np.array([self.sog * math.cos(self.cog), self.sog * math.sin(self.cog)])


def tracks_from_array(states: ArrayLike, lengths_m: ArrayLike) -> list[ShipTrack]:
    """ShipTracks from an (N, 5) array of [x_n, y_n, psi, sog, cog] rows and N lengths (m)."""
    arr = finite_array(states, "states", 5)
    if arr.ndim != 2:
        raise ValueError(f"states must have shape (N, 5), got {arr.shape}")
    lengths = finite_array(lengths_m, "lengths_m")
    lengths = np.broadcast_to(lengths, (arr.shape[0],)) if lengths.ndim == 0 else lengths
    if lengths.shape != (arr.shape[0],):
        raise ValueError(f"lengths_m must have shape ({arr.shape[0]},), got {lengths.shape}")
    return [ShipTrack(float(r[0]), float(r[1]), float(r[2]), float(r[3]), float(r[4]), float(length))
            for r, length in zip(arr, lengths, strict=True)]


def relative_velocity(own: ShipTrack, target: ShipTrack) -> tuple[float, float]:
    """Target minus own velocity over ground (v_n, v_e), m/s, from sog and cog."""
    return (target.sog * math.cos(target.cog) - own.sog * math.cos(own.cog),
            target.sog * math.sin(target.cog) - own.sog * math.sin(own.cog))  # fmt: skip
