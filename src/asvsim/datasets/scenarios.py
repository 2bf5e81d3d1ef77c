"""Scenario specs for dataset generation: a world (`Scene`) and, where it has one, a path to sail.

Accepted specs:
- `pcg:SEED` or `pcg:SEED:SEGMENTS`: a procedural port channel (`asvsim.world.pcg`); the path is its
  centre line.
- a bundled scenario name (`lake`, `port`, `canal`, `pcg_port`) or a scenario file, loaded by the one
  scenario loader, `asvsim.sim.load_scenario` (so a dataset scenario is validated like any other);
  the path is `scene.metadata["path"]` when present (an (M, 2) polyline in world NED), else the
  centre line of a `[world.pcg]` world, else the first vessel's start pose -> the scenario's
  `goal`; without any, the vessel takes random poses only.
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


def scenario_world(spec: str) -> ScenarioWorld:
    """Resolve a dataset scenario spec (see the module docstring); ValueError naming the spec if unknown."""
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
    from asvsim.sim import load_scenario
    from asvsim.world.environments import list_scenarios

    try:
        sc = load_scenario(spec)
    except FileNotFoundError as exc:
        raise ValueError(
            f"scenario {spec!r}: unknown; use pcg:SEED[:SEGMENTS], a scenario file or one of "
            f"{', '.join(list_scenarios())}"
        ) from exc
    scene = sc.scene
    path = scene.metadata.get("path") if isinstance(scene.metadata, dict) else None
    if path is None and sc.port is not None:
        path = sc.port.centre_n
    start = sc.vessels[0].eta0_n
    if path is None and start is not None and sc.goal_n is not None:
        path = [start[:2], sc.goal_n]
    return ScenarioWorld(spec, scene, None if path is None else np.asarray(path, dtype=float).reshape(-1, 2))
