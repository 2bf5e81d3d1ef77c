"""`StaticCollider.clearance_geometry`: one geometry whose distance is the clearance (the core's batched screen)."""

from __future__ import annotations

import numpy as np
import shapely

from asvsim.world.collision import StaticCollider
from asvsim.world.pcg import generate_port


def test_clearance_geometry_distance_equals_clearance():
    port = generate_port(segments=5, seed=4)
    col = StaticCollider(port.scene)
    geom = col.clearance_geometry(1.5, 0.5)
    rng = np.random.default_rng(0)
    pts = port.centre_n[:-1] + rng.uniform(0, 1, (len(port.centre_n) - 1, 1)) * np.diff(port.centre_n, axis=0)
    pts = np.vstack([pts, pts + rng.normal(0, 15, pts.shape)])  # some on the quay (clearance 0)
    got = shapely.distance(np.array([geom] * len(pts), dtype=object), shapely.points(pts))
    ref = np.array([col.clearance(p, 1.5, 0.5) for p in pts])
    np.testing.assert_allclose(got, ref, atol=1e-9)
    assert (ref == 0).any() and (ref > 1).any()
    assert col.clearance_geometry(1.5, 0.5) is geom  # cached per (air draft, draft)
