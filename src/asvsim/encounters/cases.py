"""The data model of an encounter case: ships, their routes, the designed encounter, the world, the scale.

Frames and units: world NED from the case origin (x north, y east), metres; heading `psi` clockwise from
north in rad, wrapped to (-pi, pi]; speeds m/s over ground; times s. The own ship of a sea case starts at
the origin unless the source puts it elsewhere.

Types
-----
- `ShipSpec`: one ship: a vessel from the asvsim registry (`asvsim.vessels.list_vessels()`) or a generic
  hull given by `length_m` / `beam_m`; start pose; speed; route waypoints (M, 2); behaviour
  ("constant" | "waypoints" | "reactive"); `ignores_rules`.
- `CaseScale`: the own-ship length the case is defined for and the length factor applied so far
  (see `asvsim.encounters.scaling`).
- `WorldSpec`: which world the case sails in: open deep water sized from the routes, a procedural port
  channel, or a channel with a crossing branch (a junction); see `asvsim.encounters.world`.
- `EncounterCase`: suite, 1-based index, name, own ship and its goal, 1-3 targets, the designed
  encounter type per target (`ENCOUNTER_TYPES`, as seen from the own ship), the designed CPA (m) and
  TCPA (s) per target where the source gives them, the geodetic origin where the source is geodetic,
  the scale, a suggested duration.

Every type validates on construction (ValueError naming the field and what is allowed) and has a JSON
round trip: `to_dict()` gives plain JSON types, `from_dict(d)` rebuilds an equal value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

from asvsim.vessels import get_vessel, list_vessels

ENCOUNTER_TYPES = (
    "head-on",
    "overtaking-give-way",  # the own ship overtakes the target (own gives way, Rule 13)
    "overtaking-stand-on",  # the target overtakes the own ship (own stands on)
    "crossing-give-way",  # the target crosses from starboard (own gives way, Rule 15)
    "crossing-stand-on",  # the target crosses from port (own stands on, Rule 17)
)
BEHAVIOURS = ("constant", "waypoints", "reactive")
EncounterType = Literal[
    "head-on", "overtaking-give-way", "overtaking-stand-on", "crossing-give-way", "crossing-stand-on"
]
Behaviour = Literal["constant", "waypoints", "reactive"]
WORLD_KINDS = ("open_water", "channel", "junction", "scenario")


def wrap_pi(angle: float) -> float:
    """`angle` (rad) wrapped to (-pi, pi]."""
    a = math.remainder(float(angle), 2.0 * math.pi)
    return math.pi if a == -math.pi else a


def _finite(value: Any, where: str, *, lo: float | None = None, lo_open: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{where}: must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{where}: must be finite, got {v}")
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise ValueError(f"{where}: must be {'>' if lo_open else '>='} {lo}, got {v}")
    return v


def _points(value: Any, where: str) -> tuple[tuple[float, float], ...]:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}: must be an (M, 2) array of (x_n, y_n) metres") from exc
    if arr.size == 0:
        return ()
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{where}: must be an (M, 2) array of (x_n, y_n) metres, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{where}: every waypoint must be finite")
    return tuple((float(x), float(y)) for x, y in arr)


def _opt_float(value: Any, where: str, lo: float) -> float | None:
    return None if value is None else _finite(value, where, lo=lo)


@dataclass(frozen=True, kw_only=True)
class ShipSpec:
    """One ship of a case.

    Attributes:
        name: label ("own", "target_1", ...), non-empty.
        x_n, y_n: start position, world NED, m.
        psi: start heading, rad, clockwise from north (wrapped to (-pi, pi] on construction).
        speed_mps: speed over ground, m/s (>= 0).
        vessel: a name of `asvsim.vessels.list_vessels()`, or None for a generic hull.
        length_m, beam_m: hull size, m (> 0). With `vessel` they come from the registry (giving other
            values is an error); without it both are required.
        route_n: waypoints ((x_n, y_n), ...) in m, world NED; the first is usually the start.
        behaviour: "constant" (course and speed kept), "waypoints" (follows `route_n`) or "reactive"
            (COLREG-reactive: gives way by Rules 13-17, stands on otherwise).
        ignores_rules: True for a reactive ship that does not apply the rules (it keeps its plan).
    """

    name: str
    x_n: float
    y_n: float
    psi: float
    speed_mps: float
    vessel: str | None = None
    length_m: float | None = None
    beam_m: float | None = None
    route_n: tuple[tuple[float, float], ...] = ()
    behaviour: Behaviour = "constant"
    ignores_rules: bool = False

    def __post_init__(self) -> None:
        w = f"ship {self.name!r}" if isinstance(self.name, str) and self.name else "ship"
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"{w}.name: must be a non-empty string, got {self.name!r}")
        for key in ("x_n", "y_n", "psi"):
            object.__setattr__(self, key, _finite(getattr(self, key), f"{w}.{key}"))
        object.__setattr__(self, "psi", wrap_pi(self.psi))
        object.__setattr__(self, "speed_mps", _finite(self.speed_mps, f"{w}.speed_mps", lo=0.0))
        if self.vessel is not None:
            if self.vessel not in list_vessels():
                raise ValueError(f"{w}.vessel: must be one of {list_vessels()} or None, got {self.vessel!r}")
            params = get_vessel(self.vessel)
            for key, ref in (("length_m", params.length_m), ("beam_m", params.beam_m)):
                given = getattr(self, key)
                if given is not None and not math.isclose(float(given), ref, rel_tol=1e-9):
                    raise ValueError(f"{w}.{key}: vessel {self.vessel!r} has {ref} m, got {given}")
                object.__setattr__(self, key, float(ref))
        else:
            for key in ("length_m", "beam_m"):
                if getattr(self, key) is None:
                    raise ValueError(f"{w}.{key}: required (m, > 0) for a generic ship (vessel=None)")
                object.__setattr__(self, key, _finite(getattr(self, key), f"{w}.{key}", lo=0.0, lo_open=True))
        object.__setattr__(self, "route_n", _points(self.route_n, f"{w}.route_n"))
        if self.behaviour not in BEHAVIOURS:
            raise ValueError(f"{w}.behaviour: must be one of {BEHAVIOURS}, got {self.behaviour!r}")
        if self.behaviour == "waypoints" and len(self.route_n) < 2:
            raise ValueError(f"{w}.route_n: behaviour 'waypoints' needs at least 2 waypoints")
        if not isinstance(self.ignores_rules, bool):
            raise ValueError(f"{w}.ignores_rules: must be true or false, got {self.ignores_rules!r}")

    @property
    def position_n(self) -> np.ndarray:
        """(2,) start position (x_n, y_n), m."""
        return np.array([self.x_n, self.y_n])

    @property
    def velocity_n(self) -> np.ndarray:
        """(2,) start velocity over ground (north, east), m/s, along the heading."""
        return self.speed_mps * np.array([math.cos(self.psi), math.sin(self.psi)])

    @property
    def route_array(self) -> np.ndarray:
        """The route as an (M, 2) float array, m (M = 0 when there is none)."""
        return np.asarray(self.route_n, dtype=float).reshape(-1, 2)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (lists for the route)."""
        return {
            "name": self.name, "x_n": self.x_n, "y_n": self.y_n, "psi": self.psi, "speed_mps": self.speed_mps,
            "vessel": self.vessel, "length_m": self.length_m, "beam_m": self.beam_m,
            "route_n": [list(p) for p in self.route_n], "behaviour": self.behaviour,
            "ignores_rules": self.ignores_rules,
        }  # fmt: skip

    @staticmethod
    def from_dict(d: dict[str, Any]) -> ShipSpec:
        """Inverse of `to_dict` (unknown keys are an error)."""
        _check_keys(d, set(ShipSpec.__dataclass_fields__), "ship")
        data = dict(d)
        if data.get("vessel") is not None:  # dimensions follow the registry
            data.pop("length_m", None)
            data.pop("beam_m", None)
        return ShipSpec(**data)


@dataclass(frozen=True)
class CaseScale:
    """How a case is scaled (Froude, see `asvsim.encounters.scaling`).

    Attributes:
        reference_length_m: own-ship length the source defines the case for, m (> 0).
        factor: length factor lambda applied since the source (1.0 = as defined); speeds and times
            carry sqrt(lambda).
        vessel: the own vessel the case was scaled to, or None.
    """

    reference_length_m: float
    factor: float = 1.0
    vessel: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "reference_length_m", _finite(self.reference_length_m, "scale.reference_length_m", lo=0, lo_open=True)
        )
        object.__setattr__(self, "factor", _finite(self.factor, "scale.factor", lo=0.0, lo_open=True))
        if self.vessel is not None and not isinstance(self.vessel, str):
            raise ValueError(f"scale.vessel: must be a vessel name or None, got {self.vessel!r}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {"reference_length_m": self.reference_length_m, "factor": self.factor, "vessel": self.vessel}

    @staticmethod
    def from_dict(d: dict[str, Any]) -> CaseScale:
        """Inverse of `to_dict`."""
        _check_keys(d, set(CaseScale.__dataclass_fields__), "scale")
        return CaseScale(**d)


@dataclass(frozen=True)
class WorldSpec:
    """The world a case sails in (built by `asvsim.encounters.world.case_scene`).

    Attributes:
        kind: "open_water" (deep water, extent from the routes plus `margin_m`), "channel" (a procedural
            port channel of `asvsim.world.pcg`) or "junction" (that channel with a straight branch crossing
            it at centre-line joint `branch_at`).
        margin_m: open water: margin around every route and start point, m (> 0).
        seed, segments, segment_length_m, width_m, angle_deg, depth_m: channel: `PortParams` with fixed
            segment length and width (m), turns drawn in [-angle_deg, angle_deg] (deg), depth (m).
        branch_at: junction: centre-line point index (1..segments-1) where the branch crosses.
        branch_length_m: junction: total branch length across the channel, m.
        scenario: kind "scenario": the world of this scenario file or bundled scenario name (a chart world,
            a port, ...); the case's ships are placed in it by `asvsim.encounters.world.place_case`.
    """

    kind: str = "open_water"
    margin_m: float = 2000.0
    seed: int = 0
    segments: int = 0
    segment_length_m: float = 0.0
    width_m: float = 0.0
    angle_deg: float = 0.0
    depth_m: float = 10.0
    branch_at: int = 0
    branch_length_m: float = 0.0
    scenario: str = ""

    def __post_init__(self) -> None:
        if self.kind not in WORLD_KINDS:
            raise ValueError(f"world.kind: must be one of {WORLD_KINDS}, got {self.kind!r}")
        if not isinstance(self.scenario, str) or (self.kind == "scenario") != bool(self.scenario):
            raise ValueError(f"world.scenario: a scenario file or name for kind 'scenario' only, got {self.scenario!r}")
        object.__setattr__(self, "margin_m", _finite(self.margin_m, "world.margin_m", lo=0.0, lo_open=True))
        object.__setattr__(self, "depth_m", _finite(self.depth_m, "world.depth_m", lo=0.0, lo_open=True))
        for key in ("seed", "segments", "branch_at"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
                raise ValueError(f"world.{key}: must be an integer >= 0, got {v!r}")
            object.__setattr__(self, key, int(v))
        for key in ("segment_length_m", "width_m", "angle_deg", "branch_length_m"):
            object.__setattr__(self, key, _finite(getattr(self, key), f"world.{key}", lo=0.0))
        if self.kind in ("channel", "junction"):
            if self.segments < 1:
                raise ValueError(f"world.segments: a {self.kind} needs >= 1 segment, got {self.segments}")
            for key in ("segment_length_m", "width_m"):
                if getattr(self, key) <= 0:
                    raise ValueError(f"world.{key}: must be > 0 for a {self.kind}")
            if self.angle_deg > 90:
                raise ValueError(f"world.angle_deg: must be in [0, 90], got {self.angle_deg}")
        if self.kind == "junction":
            if not 1 <= self.branch_at <= self.segments - 1:
                raise ValueError(f"world.branch_at: must be in 1..{self.segments - 1}, got {self.branch_at}")
            if self.branch_length_m <= self.width_m:
                raise ValueError(
                    f"world.branch_length_m: must exceed width_m ({self.width_m}), got {self.branch_length_m}"
                )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {k: getattr(self, k) for k in WorldSpec.__dataclass_fields__}

    @staticmethod
    def from_dict(d: dict[str, Any]) -> WorldSpec:
        """Inverse of `to_dict`."""
        _check_keys(d, set(WorldSpec.__dataclass_fields__), "world")
        return WorldSpec(**d)


@dataclass(frozen=True, kw_only=True)
class EncounterCase:
    """One encounter: own ship, goal, 1-3 targets and what the encounter was designed to be.

    Attributes:
        suite: suite name ("trafficgen", "imazu", "channel", "random", or a user's).
        index: 1-based number within the suite.
        name: short label (e.g. "HO, CR-GW").
        own: the own ship (`behaviour` is ignored: the planner under test steers it).
        goal_n: own goal (x_n, y_n), m.
        targets: 1-3 target ships.
        encounter_types: designed type per target (`ENCOUNTER_TYPES`), as seen from the own ship.
        cpa_m: designed CPA per target, m (None where the source gives none).
        tcpa_s: designed TCPA per target from t = 0, s (None where the source gives none).
        origin_lat_lon: geodetic (lat, lon) in degrees of the NED origin where the source is geodetic.
        scale: the scale the case is at.
        duration_s: suggested simulated duration, s (> 0).
        world: the world it sails in.
        description: free text (source, notes).
    """

    suite: str
    index: int
    name: str
    own: ShipSpec
    goal_n: tuple[float, float]
    targets: tuple[ShipSpec, ...]
    encounter_types: tuple[str, ...]
    cpa_m: tuple[float | None, ...]
    tcpa_s: tuple[float | None, ...]
    scale: CaseScale
    duration_s: float
    origin_lat_lon: tuple[float, float] | None = None
    world: WorldSpec = field(default_factory=WorldSpec)
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.suite, str) or not self.suite or ":" in self.suite:
            raise ValueError(f"case.suite: must be a non-empty string without ':', got {self.suite!r}")
        if isinstance(self.index, bool) or not isinstance(self.index, (int, np.integer)) or self.index < 1:
            raise ValueError(f"case.index: must be an integer >= 1 (1-based), got {self.index!r}")
        object.__setattr__(self, "index", int(self.index))
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"case.name: must be a non-empty string, got {self.name!r}")
        if not isinstance(self.own, ShipSpec):
            raise ValueError(f"case.own: must be a ShipSpec, got {type(self.own).__name__}")
        goal = _points([self.goal_n], "case.goal_n")
        object.__setattr__(self, "goal_n", goal[0])
        targets = tuple(self.targets)
        if not 1 <= len(targets) <= 3:
            raise ValueError(f"case.targets: must hold 1 to 3 ships, got {len(targets)}")
        for i, t in enumerate(targets):
            if not isinstance(t, ShipSpec):
                raise ValueError(f"case.targets[{i}]: must be a ShipSpec, got {type(t).__name__}")
        names = [self.own.name, *(t.name for t in targets)]
        if len(set(names)) != len(names):
            raise ValueError(f"case.targets: ship names must be unique, got {names}")
        object.__setattr__(self, "targets", targets)
        n = len(targets)
        types = tuple(self.encounter_types)
        if len(types) != n:
            raise ValueError(f"case.encounter_types: one per target ({n}), got {len(types)}")
        for i, k in enumerate(types):
            if k not in ENCOUNTER_TYPES:
                raise ValueError(f"case.encounter_types[{i}]: must be one of {ENCOUNTER_TYPES}, got {k!r}")
        object.__setattr__(self, "encounter_types", types)
        for key in ("cpa_m", "tcpa_s"):
            vals = tuple(getattr(self, key))
            if len(vals) != n:
                raise ValueError(f"case.{key}: one per target ({n}, None where unknown), got {len(vals)}")
            object.__setattr__(self, key, tuple(_opt_float(v, f"case.{key}[{i}]", 0.0) for i, v in enumerate(vals)))
        if not isinstance(self.scale, CaseScale):
            raise ValueError(f"case.scale: must be a CaseScale, got {type(self.scale).__name__}")
        object.__setattr__(self, "duration_s", _finite(self.duration_s, "case.duration_s", lo=0.0, lo_open=True))
        if self.origin_lat_lon is not None:
            lat, lon = (_finite(v, f"case.origin_lat_lon[{i}]") for i, v in enumerate(self.origin_lat_lon))
            if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
                raise ValueError(f"case.origin_lat_lon: (lat, lon) degrees out of range, got ({lat}, {lon})")
            object.__setattr__(self, "origin_lat_lon", (lat, lon))
        if not isinstance(self.world, WorldSpec):
            raise ValueError(f"case.world: must be a WorldSpec, got {type(self.world).__name__}")
        if not isinstance(self.description, str):
            raise ValueError("case.description: must be a string")

    @property
    def key(self) -> str:
        """The key "suite:index" that `get_case` takes."""
        return f"{self.suite}:{self.index}"

    @property
    def ships(self) -> tuple[ShipSpec, ...]:
        """Own ship first, then the targets."""
        return (self.own, *self.targets)

    def replace(self, **changes: Any) -> EncounterCase:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (`json.dumps(case.to_dict())` works)."""
        return {
            "suite": self.suite, "index": self.index, "name": self.name, "own": self.own.to_dict(),
            "goal_n": list(self.goal_n), "targets": [t.to_dict() for t in self.targets],
            "encounter_types": list(self.encounter_types), "cpa_m": list(self.cpa_m), "tcpa_s": list(self.tcpa_s),
            "scale": self.scale.to_dict(), "duration_s": self.duration_s,
            "origin_lat_lon": None if self.origin_lat_lon is None else list(self.origin_lat_lon),
            "world": self.world.to_dict(), "description": self.description,
        }  # fmt: skip

    @staticmethod
    def from_dict(d: dict[str, Any]) -> EncounterCase:
        """Inverse of `to_dict`; ValueError naming the field for a malformed dict."""
        _check_keys(d, set(EncounterCase.__dataclass_fields__), "case")
        for key in ("suite", "index", "name", "own", "goal_n", "targets", "encounter_types", "cpa_m", "tcpa_s",
                    "scale", "duration_s"):  # fmt: skip
            if key not in d:
                raise ValueError(f"case.{key}: required")
        if not isinstance(d["targets"], list):
            raise ValueError("case.targets: must be a list of ship tables")
        origin = d.get("origin_lat_lon")
        return EncounterCase(
            suite=d["suite"], index=d["index"], name=d["name"], own=ShipSpec.from_dict(d["own"]),
            goal_n=tuple(d["goal_n"]), targets=tuple(ShipSpec.from_dict(t) for t in d["targets"]),
            encounter_types=tuple(d["encounter_types"]), cpa_m=tuple(d["cpa_m"]), tcpa_s=tuple(d["tcpa_s"]),
            scale=CaseScale.from_dict(d["scale"]), duration_s=d["duration_s"],
            origin_lat_lon=None if origin is None else tuple(origin),
            world=WorldSpec.from_dict(d["world"]) if "world" in d else WorldSpec(),
            description=d.get("description", ""),
        )  # fmt: skip


def _check_keys(d: Any, allowed: set[str], where: str) -> None:
    if not isinstance(d, dict):
        raise ValueError(f"{where}: must be a table (dict), got {type(d).__name__}")
    unknown = sorted(set(d) - allowed)
    if unknown:
        raise ValueError(f"{where}: unknown keys {unknown}; allowed {sorted(allowed)}")


def with_target_behaviour(
    case: EncounterCase,
    behaviour: Behaviour,
    *,
    ignore_share: float = 0.0,
    rng: np.random.Generator | None = None,
) -> EncounterCase:
    """A copy of `case` whose targets all have `behaviour`; a seeded share of them ignores the rules.

    Each target ignores the rules with probability `ignore_share` (in [0, 1]), drawn in target order
    from `rng` (required when 0 < ignore_share < 1; 0 and 1 need none).
    """
    if behaviour not in BEHAVIOURS:
        raise ValueError(f"behaviour: must be one of {BEHAVIOURS}, got {behaviour!r}")
    share = _finite(ignore_share, "ignore_share", lo=0.0)
    if share > 1.0:
        raise ValueError(f"ignore_share: must be in [0, 1], got {share}")
    if 0.0 < share < 1.0 and not isinstance(rng, np.random.Generator):
        raise ValueError("rng: a numpy.random.Generator is required when 0 < ignore_share < 1")
    targets = []
    for t in case.targets:
        ignores = share >= 1.0 or (share > 0.0 and bool(rng.random() < share))  # type: ignore[union-attr]
        targets.append(replace(t, behaviour=behaviour, ignores_rules=ignores))
    return case.replace(targets=tuple(targets))
