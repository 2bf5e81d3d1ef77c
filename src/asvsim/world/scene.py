"""Scene model: every object has a semantic class, an instance id and a name.

Frames: world NED from the scenario origin (x north, y east, z down), metres. Heights above the
water surface are therefore *negative* z: a 10 m high quay building spans z in [-10, 0].

This module holds the value types that the sensors and renderers read. The example worlds,
procedural channels and traffic build `Scene` values (see the rest of `asvsim.world`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np


class SemanticClass(enum.IntEnum):
    """Semantic class of a scene object (also the class id written into datasets)."""

    UNKNOWN = 0
    WATER = 1
    SKY = 2
    LAND = 3
    QUAY_WALL = 4
    BUILDING = 5
    BRIDGE = 6
    PIER = 7
    BUOY = 8
    VESSEL = 9
    VEGETATION = 10
    CRANE = 11
    LOCK = 12
    JETTY = 13


@dataclass(frozen=True)
class TriangleMesh:
    """A triangle soup in the world NED frame.

    Attributes:
        vertices_n: (V, 3) float64 vertex positions, world NED, metres.
        triangles: (T, 3) int32 vertex indices, counter-clockwise seen from outside in an
            (x north, y east, z up) view, i.e. outward normals.
        object_index: (T,) int32 index of the owning object in `Scene.objects`.
    """

    vertices_n: np.ndarray
    triangles: np.ndarray
    object_index: np.ndarray

    @staticmethod
    def empty() -> TriangleMesh:
        """A mesh with no triangles."""
        return TriangleMesh(
            np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32), np.zeros((0,), dtype=np.int32)
        )

    @staticmethod
    def concatenate(meshes: list[TriangleMesh]) -> TriangleMesh:
        """Join meshes, re-indexing the triangles (object indices are kept as given)."""
        if not meshes:
            return TriangleMesh.empty()
        offsets = np.cumsum([0] + [len(m.vertices_n) for m in meshes[:-1]])
        return TriangleMesh(
            np.concatenate([m.vertices_n for m in meshes]),
            np.concatenate([m.triangles + o for m, o in zip(meshes, offsets, strict=True)]).astype(np.int32),
            np.concatenate([m.object_index for m in meshes]).astype(np.int32),
        )


@dataclass(frozen=True)
class SceneObject:
    """One named object of the scene.

    Attributes:
        instance_id: unique non-negative id within the scene (segmentation id).
        name: unique name (what AirSim calls the object / segmentation name).
        semantic: semantic class.
        footprint_n: (P, 2) polygon outline in world NED (x, y), metres, counter-clockwise in
            (north, east) coordinates is not required; empty for objects without a footprint.
        z_top: z of the top surface (NED, negative is above water), metres.
        z_bottom: z of the bottom surface, metres.
        static: False for objects that move (vessels, traffic).
    """

    instance_id: int
    name: str
    semantic: SemanticClass
    footprint_n: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    z_top: float = 0.0
    z_bottom: float = 0.0
    static: bool = True
