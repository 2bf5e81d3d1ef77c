"""Vessel registry: vessel models as TOML data; adding one takes a file, no code.

A vessel TOML has the top-level keys name, display_name, model ("fossen" | "mariner"),
sources (list of citations), length_m, beam_m, draft_m, block_coefficient, design_speed_mps,
mass_matrix (fossen), a [damping] table (fossen, `asvsim.dynamics.params.DAMPING_FIELDS`) or a
[mariner] table (`MARINER_FIELDS`), a [wind] table and one [[thrusters]] table per thruster
(x_m, y_m, max_thrust_n, min_thrust_n, max_angle_rad, tau_thrust_s, tau_angle_s).
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.dynamics.params import DAMPING_FIELDS, MARINER_FIELDS, ThrusterParams, VesselParams, WindParams

REQUIRED = ("name", "display_name", "model", "length_m", "beam_m", "draft_m", "block_coefficient",
            "design_speed_mps", "wind", "thrusters")
THRUSTER_KEYS = ("x_m", "y_m", "max_thrust_n", "min_thrust_n", "max_angle_rad", "tau_thrust_s", "tau_angle_s")
WIND_KEYS = ("frontal_area_m2", "lateral_area_m2", "c_x", "c_y", "c_n")

_user_vessels: dict[str, VesselParams] = {}


def _number(table: dict[str, Any], key: str, where: str) -> float:
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{where}{key} must be a number, got {value!r}")
    return float(value)


def vessel_from_dict(data: dict[str, Any], origin: str = "<dict>") -> VesselParams:
    """Build and validate a VesselParams from parsed TOML; every missing field is reported at once."""
    missing = [k for k in REQUIRED if k not in data]
    model = data.get("model")
    if model == "fossen":
        missing += [k for k in ("mass_matrix", "damping") if k not in data]
        missing += [f"damping.{k}" for k in DAMPING_FIELDS if k not in data.get("damping", {})]
    elif model == "mariner":
        missing += [f"mariner.{k}" for k in MARINER_FIELDS if k not in data.get("mariner", {})]
    elif model is not None:
        raise ValueError(f"{origin}: model must be 'fossen' or 'mariner', got {model!r}")
    for i, t in enumerate(data.get("thrusters", []) or []):
        missing += [f"thrusters[{i}].{k}" for k in THRUSTER_KEYS[:3] if k not in t]
    missing += [f"wind.{k}" for k in WIND_KEYS[:2] if k not in data.get("wind", {})]
    if missing:
        raise ValueError(f"{origin}: missing field(s): {', '.join(missing)}")
    try:
        thrusters = tuple(
            ThrusterParams(**{k: _number(t, k, f"thrusters[{i}].") for k in THRUSTER_KEYS if k in t})
            for i, t in enumerate(data["thrusters"])
        )
        unknown = [f"thrusters[{i}].{k}" for i, t in enumerate(data["thrusters"]) for k in t if k not in THRUSTER_KEYS]
        unknown += [f"wind.{k}" for k in data["wind"] if k not in WIND_KEYS]
        if unknown:
            raise ValueError(f"unknown field(s) {', '.join(unknown)}")
        wind = WindParams(**{k: _number(data["wind"], k, "wind.") for k in WIND_KEYS if k in data["wind"]})
        kwargs: dict[str, Any] = dict(
            name=str(data["name"]).lower(), display_name=str(data["display_name"]), model=model,
            sources=tuple(str(s) for s in data.get("sources", [])), thrusters=thrusters, wind=wind,
            **{k: _number(data, k, "") for k in REQUIRED[3:8]},
        )
        if model == "fossen":
            M = np.array(data["mass_matrix"], dtype=float)
            kwargs["mass_matrix"] = M
            kwargs["damping"] = {k: _number(data["damping"], k, "damping.") for k in DAMPING_FIELDS}
        else:
            kwargs["mariner"] = {k: _number(data["mariner"], k, "mariner.") for k in MARINER_FIELDS}
        return VesselParams(**kwargs)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{origin}: {exc}") from None


def load_vessel_toml(path: str | Path) -> VesselParams:
    """Load a vessel from a TOML file (see the module docstring for its keys)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: malformed TOML: {exc}") from None
    return vessel_from_dict(data, str(path))


def _builtin_names() -> list[str]:
    files = resources.files("asvsim.vessels") / "data"
    return sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".toml"))


def list_vessels() -> list[str]:
    """Names of every registered vessel (built-in and registered at run time), sorted.

    Examples:
        >>> list_vessels()[:4]
        ['cybership2', 'mariner', 'milliampere', 'qiuxin']
    """
    return sorted(set(_builtin_names()) | set(_user_vessels))


def register_vessel(params: VesselParams) -> None:
    """Register a vessel for this process under `params.name` (overrides nothing built in)."""
    if params.name in _builtin_names():
        raise ValueError(f"vessel name {params.name!r} is built in; choose another name")
    _user_vessels[params.name] = params


_ALIASES = {"cybershipii": "cybership2", "cybership": "cybership2", "qiuxin5": "qiuxin", "qiuxinno5": "qiuxin"}
_cache: dict[str, VesselParams] = {}


def get_vessel(name: str) -> VesselParams:
    """The vessel registered as `name` (case-insensitive; ASVSim's VehicleType names work).

    Examples:
        >>> p = get_vessel("MilliAmpere")
        >>> p.name, p.length_m
        ('milliampere', 5.0)
    """
    key = str(name).lower().replace(" ", "").replace("_", "").replace(".", "").replace("-", "")
    key = _ALIASES.get(key, key)
    if key in _user_vessels:
        return _user_vessels[key]
    if key not in _cache:
        if key not in _builtin_names():
            raise ValueError(f"unknown vessel {name!r}; known vessels: {', '.join(list_vessels())}")
        path = resources.files("asvsim.vessels") / "data" / f"{key}.toml"
        _cache[key] = vessel_from_dict(tomllib.loads(path.read_text()), f"vessels/data/{key}.toml")
    return _cache[key]
