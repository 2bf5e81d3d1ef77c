"""Meshes with known geometry for the sensor tests (written here, independent of asvsim.world)."""

from __future__ import annotations

import numpy as np

from asvsim.world.scene import TriangleMesh

# faces of the unit cube as vertex quads; vertices indexed by bits (x, y, z)
_QUADS = [
    (0, 2, 6, 4),  # z = lo side? fixed by orientation check below
    (1, 5, 7, 3),
    (0, 1, 3, 2),
    (4, 6, 7, 5),
    (0, 4, 5, 1),
    (2, 3, 7, 6),
]


def box(lo: tuple[float, float, float], hi: tuple[float, float, float], object_index: int = 0) -> TriangleMesh:
    """Closed axis-aligned box [lo, hi] (world NED) with outward normals cross(v1-v0, v2-v0)."""
    lo_a, hi_a = np.asarray(lo, float), np.asarray(hi, float)
    verts = np.array([[(hi_a if (i >> a) & 1 else lo_a)[a] for a in (0, 1, 2)] for i in range(8)])
    centre = verts.mean(axis=0)
    tris = []
    for q in _QUADS:
        for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
            a, b, c = verts[list(t)]
            n = np.cross(b - a, c - a)
            if np.dot(n, a - centre) < 0:  # make it point outward
                t = (t[0], t[2], t[1])
            tris.append(t)
    tri = np.array(tris, dtype=np.int32)
    return TriangleMesh(verts, tri, np.full(len(tri), object_index, np.int32))


def signed_volume(mesh: TriangleMesh) -> float:
    """Signed volume of a closed mesh (positive for outward normals)."""
    v = mesh.vertices_n[mesh.triangles]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)
