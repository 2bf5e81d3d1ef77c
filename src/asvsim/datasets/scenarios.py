"""Scenario specs for dataset generation: a world (`Scene`) and, where it has one, a path to sail.

Accepted specs:
- `pcg:SEED` or `pcg:SEED:SEGMENTS`: a procedural port channel (`asvsim.world.pcg`); the path is its
  centre line.
- a bundled scenario name (`lake`, `port`, `canal`, `pcg_port`) or a scenario file
  (`asvsim.world.environments.load_world`); the path is `scene.metadata["path"]` when present (an
  (M, 2) polyline in world NED), else the first vessel's start pose -> the scenario's `goal`, else
  the PCG goals; without any, the vessel takes random poses only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asvsim.world.scene import Scene


@dataclass(frozen=True, eq=False)
class ScenarioWorld:
    """A resolved scenario: the scene and an optional (M, 2) path polyline (world NED, metres)."""

    spec: str
    scene: Scene
    path_n: np.ndarray | None


def _path_from_table(data: dict) -> np.ndarray | None:
    """Start of the first vessel -> `goal` of a scenario table, when both are given."""
    goal = data.get("goal")
    vessels = data.get("vessels") or []
    pose = vessels[0].get("pose") if vessels and isinstance(vessels[0], dict) else None
    if goal is None or pose is None:
        return None
    return np.array([[float(pose[0]), float(pose[1])], [float(goal[0]), float(goal[1])]])


def load_scenario(spec: str) -> ScenarioWorld:
    """Resolve a scenario spec (see the module docstring); ValueError naming the spec if unknown."""
    if not isinstance(spec, str) or not spec:
        raise ValueError(f"scenario must be a non-empty string, got {spec!r}")
    if spec.startswith("pcg:"):
        parts = spec.split(":")
        try:
            seed = int(parts[1])
            segments = int(parts[2]) if len(parts) > 2 else 6
        except (IndexError, ValueError) as exc:
            raise ValueError(f"scenario {spec!r}: expected pcg:SEED or pcg:SEED:SEGMENTS (integers)") from exc
        from asvsim.world.pcg import generate_port

        port = generate_port(segments=segments, seed=seed)
        return ScenarioWorld(spec, port.scene, np.asarray(port.centre_n, dtype=float))
    from asvsim.world.environments import list_scenarios, load_world, read_scenario_file

    try:
        scene = load_world(spec)
        data, _ = read_scenario_file(spec)
    except FileNotFoundError as exc:
        raise ValueError(
            f"scenario {spec!r}: unknown; use pcg:SEED[:SEGMENTS], a scenario file or one of "
            f"{', '.join(list_scenarios())}"
        ) from exc
    path = scene.metadata.get("path") if isinstance(scene.metadata, dict) else None
    if path is None:
        path = _path_from_table(data)
    if path is None and "goals" in scene.metadata:
        path = scene.metadata["goals"]
    return ScenarioWorld(spec, scene, None if path is None else np.asarray(path, dtype=float).reshape(-1, 2))
