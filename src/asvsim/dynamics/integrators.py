"""Fixed-step integrators: explicit Euler and classical RK4.

`euler_step` and `rk4_step` integrate any derivative function f(t, x) -> x_dot on NumPy arrays
(used for analysis and tests). `integrate_batch` is the compiled loop that `VesselDynamics.step`
uses: for each vessel of the batch it evaluates the model's derivative function (`fossen_xdot` or
`mariner_xdot`, which only return derivatives) and advances it with Euler or RK4, then wraps psi
to (-pi, pi].
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ._jit import njit
from .fossen import fossen_xdot
from .mariner import mariner_xdot

EULER, RK4 = 0, 1
MODEL_FOSSEN, MODEL_MARINER = 0, 1
INTEGRATORS = {"euler": EULER, "rk4": RK4}


def euler_step(f: Callable[[float, np.ndarray], np.ndarray], t: float, x: np.ndarray, dt: float) -> np.ndarray:
    """One explicit Euler step x + dt f(t, x)."""
    return x + dt * f(t, x)


def rk4_step(f: Callable[[float, np.ndarray], np.ndarray], t: float, x: np.ndarray, dt: float) -> np.ndarray:
    """One classical fourth-order Runge-Kutta step."""
    k1 = f(t, x)
    k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1)
    k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@njit
def _xdot(model, x, cmd, env, M, Minv, damp, thr, geo, coef, t, original, shallow, out):
    if model == MODEL_FOSSEN:
        fossen_xdot(x, cmd, env, M, Minv, damp, thr, geo, t, original, shallow, out)
    else:
        mariner_xdot(x, cmd, env, coef, geo, t, original, shallow, out)


@njit
def derivatives_batch(model, X, CMD, ENV, M, Minv, damp, thr, geo, coef, t, original, SHALLOW, OUT) -> None:
    """Write x_dot of every vessel of the batch X (N, S) into OUT (N, S)."""
    for i in range(X.shape[0]):
        _xdot(model, X[i], CMD[i], ENV[i], M, Minv, damp, thr, geo, coef, t, original, SHALLOW[i], OUT[i])


@njit
def integrate_batch(model, method, X, CMD, ENV, M, Minv, damp, thr, geo, coef, t0, dt, nsteps, original,
                    SHALLOW, wrap) -> None:
    """Advance every vessel of X (N, S) in place by `nsteps` steps of `dt` seconds.

    wrap: wrap psi to (-pi, pi] after each step (False keeps the unwrapped heading that the
    original's quaternion-based nu_c_dot bug depends on).
    """
    n, size = X.shape
    k1 = np.empty(size)
    k2 = np.empty(size)
    k3 = np.empty(size)
    k4 = np.empty(size)
    xt = np.empty(size)
    for i in range(n):
        x = X[i]
        t = t0
        for _ in range(nsteps):
            _xdot(model, x, CMD[i], ENV[i], M, Minv, damp, thr, geo, coef, t, original, SHALLOW[i], k1)
            if method == EULER:
                for j in range(size):
                    x[j] += dt * k1[j]
            else:
                for j in range(size):
                    xt[j] = x[j] + 0.5 * dt * k1[j]
                _xdot(model, xt, CMD[i], ENV[i], M, Minv, damp, thr, geo, coef, t + 0.5 * dt, original,
                      SHALLOW[i], k2)
                for j in range(size):
                    xt[j] = x[j] + 0.5 * dt * k2[j]
                _xdot(model, xt, CMD[i], ENV[i], M, Minv, damp, thr, geo, coef, t + 0.5 * dt, original,
                      SHALLOW[i], k3)
                for j in range(size):
                    xt[j] = x[j] + dt * k3[j]
                _xdot(model, xt, CMD[i], ENV[i], M, Minv, damp, thr, geo, coef, t + dt, original, SHALLOW[i],
                      k4)
                for j in range(size):
                    x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            if wrap and (x[2] > math.pi or x[2] <= -math.pi):
                x[2] = math.pi - (math.pi - x[2]) % (2.0 * math.pi)
            t += dt
