"""The compiled back-face pass of the camera culling, against a direct NumPy statement of the rule."""

from __future__ import annotations

import numpy as np

from asvsim.sensors.camera.cull_kernels import (
    BACK_FACE_MARGIN_M,
    BACK_FACE_MARGIN_REL,
    front_runs,
    plane_of_triangles,
)


def _expected(chunks, first, count, centre, ext, vertices, triangles, camera) -> list[int]:
    """Triangles kept, in order: the camera not behind the plane by more than the margin (NumPy, float64)."""
    out = []
    for c in chunks:
        dist = np.abs(camera - centre[:, c]).sum() + ext[:, c].sum()
        margin = BACK_FACE_MARGIN_M + BACK_FACE_MARGIN_REL * dist
        for t in range(first[c], first[c] + count[c]):
            a, b, d = vertices[triangles[t]]
            n = np.cross(b - a, d - a)
            length = np.linalg.norm(n)
            if length == 0 or np.dot(n / length, camera - a) >= -margin:
                out.append(t)
    return out


def test_front_runs_keep_what_can_face_the_camera_in_drawing_order():
    rng = np.random.default_rng(11)
    v = rng.uniform(-50.0, 50.0, (300, 3))
    tri = rng.integers(0, 300, (400, 3))
    tri[7] = [5, 5, 9]  # degenerate: kept
    normals, offsets = plane_of_triangles(v, tri)
    first = np.arange(0, 400, 25, dtype=np.int64)
    count = np.full(len(first), 25, dtype=np.int64)
    p = v[tri]
    lo = np.minimum.reduceat(p.min(axis=1), first)
    hi = np.maximum.reduceat(p.max(axis=1), first)
    centre, ext = np.ascontiguousarray((0.5 * (lo + hi)).T), np.ascontiguousarray((0.5 * (hi - lo)).T)
    for _ in range(20):
        chunks = rng.permutation(len(first))[: rng.integers(1, len(first))].astype(np.int64)
        cam = rng.uniform(-80.0, 80.0, 3)
        f, c = front_runs(chunks, first, count, centre, ext, normals, offsets, cam)
        kept = [int(t) for a, n in zip(f, c, strict=True) for t in range(a, a + n)]
        assert kept == _expected(chunks, first, count, centre, ext, v, tri, cam)
        assert np.all(c >= 1) and len(set(kept)) == len(kept)
        assert np.all(f[1:] != f[:-1] + c[:-1])  # runs merged where consecutive
        assert 7 in kept or 7 // 25 not in set(chunks.tolist())


def test_a_triangle_seen_edge_on_within_the_margin_is_kept():
    """Just behind the plane by less than the margin: kept (the GPU decides); by more: left out."""
    v = np.array([[10.0, 0.0, 0.0], [10.0, 1.0, 0.0], [10.0, 0.0, -1.0]])  # plane x = 10
    tri = np.array([[0, 1, 2]])
    normals, offsets = plane_of_triangles(v, tri)
    outward = normals[0]
    assert abs(abs(outward[0]) - 1.0) < 1e-12
    one = np.array([0], dtype=np.int64)
    first, count = np.array([0], dtype=np.int64), np.array([1], dtype=np.int64)
    centre = np.array([[10.0], [0.5], [-0.5]])
    ext = np.array([[0.0], [0.5], [0.5]])

    def kept(behind_m: float) -> bool:
        cam = np.array([10.0, 0.5, -0.5]) - behind_m * outward + np.array([0.0, 0.0, 0.0])
        f, _c = front_runs(one, first, count, centre, ext, normals, offsets, cam)
        return len(f) == 1

    assert kept(-1.0)  # in front
    assert kept(0.5 * BACK_FACE_MARGIN_M)  # behind, within the margin
    assert not kept(2.0 * BACK_FACE_MARGIN_M + 1e-3)
