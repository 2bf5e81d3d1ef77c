"""Value types of `asvsim.client` (ASVSim's Python types): quaternion algebra against independent references."""

from __future__ import annotations

import numpy as np

from asvsim.client import Quaternionr, Vector3r


def test_quaternion_cross_of_pure_quaternions_is_the_vector_cross_product():
    """(p q - q p) / 2 of two pure quaternions is their 3-vector cross product (it needed `__sub__`)."""
    rng = np.random.default_rng(4)
    for _ in range(20):
        a, b = rng.normal(size=3), rng.normal(size=3)
        c = Quaternionr(*a, 0.0).cross(Quaternionr(*b, 0.0))
        np.testing.assert_allclose(c.to_numpy_array(), [*np.cross(a, b), 0.0], rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(Vector3r(*a).cross(Vector3r(*b)).to_numpy_array(), np.cross(a, b), rtol=1e-5,
                                   atol=1e-6)


def test_quaternion_difference_is_componentwise():
    d = Quaternionr(1.0, 2.0, 3.0, 4.0) - Quaternionr(0.5, -1.0, 3.0, 1.0)
    assert (d.x_val, d.y_val, d.z_val, d.w_val) == (0.5, 3.0, 0.0, 3.0)
