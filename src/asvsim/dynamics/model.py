"""`VesselDynamics`: a vessel model bound to a physics mode, stepping batches of N vessels.

The state of N vessels is one float64 array `x` of shape (N, state_size):

=========  ==========================================================================
columns    meaning
=========  ==========================================================================
0, 1, 2    eta_n = x_n (north, m), y_n (east, m), psi (rad, clockwise from north)
3, 4, 5    nu_b = u, v (m/s, body frame, over ground), r (rad/s); for the Mariner u is
           the surge perturbation about U0 through the water (MSS convention)
6 .. 6+K   filtered normalised thrust commands s_k
6+K ..     filtered normalised angle commands a_k (Mariner: the rudder angle delta, rad)
=========  ==========================================================================

Physics modes: "paper" (the paper's equations done right) and "asvsim" (the original code's
quirks: yaw-arm sign, the nu_c_dot bug, mirrored wind force with gust factor, Mariner's instant
rudder delta = a - 0.5 rad ignoring thrust, wind and current, no reverse thrust).

psi is wrapped to (-pi, pi] after every step, except for small vessels in `asvsim` mode: there the
original's nu_c_dot term reads the orientation quaternion's z component sin(psi/2), whose sign
flips with every full turn, so the heading is kept unwrapped (use `wrap_angle` to report it).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Literal

import numpy as np

from . import fossen as _fossen
from .integrators import INTEGRATORS, MODEL_FOSSEN, MODEL_MARINER, derivatives_batch, integrate_batch
from .limits import MAX_CURRENT_SPEED_MPS, MAX_DEPTH_M, MAX_WIND_FORCE_N, MAX_WIND_SPEED_MPS, check_array_range
from .mariner import MAX_RUDDER_RAD, RHO_WATER
from .params import DAMPING_FIELDS, MARINER_FIELDS, VesselParams
from .shallow_water import MAX_DRAFT_DEPTH_RATIO, blockage_factor, shallow_exponent

PhysicsMode = Literal["paper", "asvsim"]
MODES = ("paper", "asvsim")


@dataclass(frozen=True, kw_only=True)
class Disturbances:
    """Environmental loads; each field is a scalar or an (N,) array broadcast over the batch.

    Attributes:
        current_speed: V_c, m/s (>= 0).
        current_dir: beta_c, world direction the current flows *towards*, rad (0 = north).
        wind_speed: V_w, m/s (>= 0); the physical wind load of `asvsim.dynamics.wind`.
        wind_dir: beta_w, world direction the wind comes *from*, rad.
        wind_force: the original's wind as a force, N (0 = none).
        wind_force_dir: world direction that force pushes *towards*, rad (the original's wind_angle).
        depth: water depth h, m (inf = deep water); drives the shallow-water correction.
    """

    current_speed: float | np.ndarray = 0.0
    current_dir: float | np.ndarray = 0.0
    wind_speed: float | np.ndarray = 0.0
    wind_dir: float | np.ndarray = 0.0
    wind_force: float | np.ndarray = 0.0
    wind_force_dir: float | np.ndarray = 0.0
    depth: float | np.ndarray = math.inf

    def __post_init__(self) -> None:
        for name in ("current_speed", "current_dir", "wind_speed", "wind_dir", "wind_force", "wind_force_dir"):
            value = np.asarray(getattr(self, name), dtype=float)
            if not np.all(np.isfinite(value)):
                raise ValueError(f"{name} must be finite, got {getattr(self, name)!r}")
        check_array_range("current_speed", self.current_speed, 0.0, MAX_CURRENT_SPEED_MPS, "m/s")
        check_array_range("wind_speed", self.wind_speed, 0.0, MAX_WIND_SPEED_MPS, "m/s")
        check_array_range("wind_force", self.wind_force, -MAX_WIND_FORCE_N, MAX_WIND_FORCE_N, "N")
        depth = np.asarray(self.depth, dtype=float)
        if np.any(np.isnan(depth)) or np.any(depth <= 0) or np.any((depth > MAX_DEPTH_M) & np.isfinite(depth)):
            raise ValueError(f"depth must be in (0, {MAX_DEPTH_M:g}] m (inf for deep water), got {self.depth!r}")
        # freeze array fields (read-only copies) so that a Disturbances value never changes after
        # construction; VesselDynamics relies on that to reuse its packed form
        for name in ("current_speed", "current_dir", "wind_speed", "wind_dir", "wind_force", "wind_force_dir",
                     "depth"):
            value = getattr(self, name)
            if isinstance(value, np.ndarray):
                frozen = np.array(value, dtype=float)
                frozen.flags.writeable = False
                object.__setattr__(self, name, frozen)

    def packed(self, n: int) -> np.ndarray:
        """The (N, 7) per-vessel vector the kernels read (see `fossen.ENV_*`)."""
        env = np.empty((n, _fossen.ENV_SIZE))
        speed = np.broadcast_to(np.asarray(self.current_speed, dtype=float), (n,))
        cdir = np.broadcast_to(np.asarray(self.current_dir, dtype=float), (n,))
        env[:, _fossen.ENV_VCX] = speed * np.cos(cdir)
        env[:, _fossen.ENV_VCY] = speed * np.sin(cdir)
        env[:, _fossen.ENV_WIND_SPEED] = self.wind_speed
        env[:, _fossen.ENV_WIND_FROM] = self.wind_dir
        env[:, _fossen.ENV_WIND_FORCE] = self.wind_force
        env[:, _fossen.ENV_FORCE_DIR] = self.wind_force_dir
        env[:, _fossen.ENV_DEPTH] = self.depth
        return env


CALM = Disturbances()


def mariner_service_resistance(params: VesselParams) -> float:
    """R0, the Mariner's resistance at U0 implied by its surge derivative, N (see `mariner`)."""
    L, U0 = params.length_m, params.design_speed_mps
    return -params.mariner["X_u"] * 0.5 * RHO_WATER * L * L * U0 * U0 / 2.0


class VesselDynamics:
    """One vessel type in one physics mode; steps a batch of N such vessels.

    Example:
        >>> from asvsim.vessels import get_vessel
        >>> dyn = VesselDynamics(get_vessel("milliampere"))
        >>> x = dyn.initial_state(1)
        >>> thrust, angle = dyn.validate_controls([[1.0, 1.0]], [[0.5, 0.5]])
        >>> x = dyn.step(x, thrust, angle, CALM, dt=0.05, nsteps=20)
        >>> bool(dyn.nu(x)[0, 0] > 0)
        True
    """

    def __init__(self, params: VesselParams, mode: PhysicsMode = "paper", integrator: str = "rk4") -> None:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {integrator!r}")
        self.params = params
        self.mode: PhysicsMode = mode
        self.integrator = integrator
        self.n_thrusters = params.n_thrusters
        self.state_size = 6 + 2 * self.n_thrusters
        self._original = mode == "asvsim"
        self._model = MODEL_FOSSEN if params.model == "fossen" else MODEL_MARINER
        K = self.n_thrusters
        thr = np.zeros((K, 7))
        for k, t in enumerate(params.thrusters):
            thr[k] = (t.x_m, t.y_m, t.max_thrust_n, t.min_thrust_n, t.max_angle_rad, t.tau_thrust_s, t.tau_angle_s)
        self._thr = thr
        self._thrust_low = np.array(
            [-1.0 if (t.reversible and not self._original) else 0.0 for t in params.thrusters]
        )
        w = params.wind
        if params.model == "fossen":
            self._M = np.array(params.mass_matrix, dtype=float)
            self._Minv = np.linalg.inv(self._M)
            self._damp = np.array([params.damping[k] for k in DAMPING_FIELDS], dtype=float)
            self._coef = np.zeros(len(MARINER_FIELDS))
            self._geo = np.array([params.length_m, w.frontal_area_m2, w.lateral_area_m2, w.c_x, w.c_y, w.c_n])
        else:
            self._M = np.eye(3)
            self._Minv = np.eye(3)
            self._damp = np.zeros(len(DAMPING_FIELDS))
            self._coef = np.array([params.mariner[k] for k in MARINER_FIELDS], dtype=float)
            self._geo = np.array([
                params.length_m, params.design_speed_mps, mariner_service_resistance(params),
                params.thrusters[0].tau_thrust_s, w.frontal_area_m2, w.lateral_area_m2, w.c_x, w.c_y, w.c_n,
            ])
        self._shallow_k = shallow_exponent(params.block_coefficient, params.beam_m, params.draft_m)
        self._packed_cache: tuple[Disturbances, int, np.ndarray, np.ndarray] | None = None

    # ------------------------------------------------------------------ state access
    def initial_state(self, n: int, eta_n: np.ndarray | None = None, nu_b: np.ndarray | None = None,
                      thrust: np.ndarray | None = None, angle: np.ndarray | None = None) -> np.ndarray:
        """A batch of N states: at rest at the origin heading north unless given.

        Filters start at thrust 0 and angle 0.5 (straight), as the original's filters; the
        Mariner starts at its service state (u = 0 perturbation, propulsion s = 1, rudder 0).
        """
        if int(n) < 1:
            raise ValueError(f"n must be >= 1, got {n!r}")
        K = self.n_thrusters
        x = np.zeros((int(n), self.state_size))
        x[:, 6 + K:] = 0.5
        if self._model == MODEL_MARINER:
            x[:, 6:6 + K] = 1.0
            x[:, 6 + K:] = 0.0
        for name, value, cols in (("eta_n", eta_n, slice(0, 3)), ("nu_b", nu_b, slice(3, 6)),
                                  ("thrust", thrust, slice(6, 6 + K)), ("angle", angle, slice(6 + K, 6 + 2 * K))):
            if value is not None:
                arr = np.asarray(value, dtype=float)
                if not np.all(np.isfinite(arr)):
                    raise ValueError(f"{name} must be finite")
                x[:, cols] = np.broadcast_to(arr, x[:, cols].shape)
        return x

    @staticmethod
    def eta(x: np.ndarray) -> np.ndarray:
        """eta_n (N, 3): x_n, y_n (m), psi (rad)."""
        return x[:, 0:3]

    @staticmethod
    def nu(x: np.ndarray) -> np.ndarray:
        """nu_b (N, 3): u, v (m/s), r (rad/s), body frame."""
        return x[:, 3:6]

    def thrust_state(self, x: np.ndarray) -> np.ndarray:
        """Filtered normalised thrust commands (N, K)."""
        return x[:, 6:6 + self.n_thrusters]

    def angle_state(self, x: np.ndarray) -> np.ndarray:
        """Filtered normalised angle commands (N, K); Mariner: rudder angle delta in rad."""
        return x[:, 6 + self.n_thrusters:]

    def speed_through_water(self, x: np.ndarray) -> np.ndarray:
        """Surge speed for reporting: u, or U0 + u for the Mariner's perturbation state (m/s)."""
        u = x[:, 3]
        return u + self.params.design_speed_mps if self._model == MODEL_MARINER else u

    def thruster_angles_rad(self, x: np.ndarray) -> np.ndarray:
        """Physical thruster angles theta (N, K), rad (Mariner: delta)."""
        if self._model == MODEL_MARINER:
            return self.angle_state(x).copy()
        return (self.angle_state(x) - 0.5) * 2.0 * self._thr[:, 4]

    # ------------------------------------------------------------------ commands
    def control_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Allowed normalised thrust range per thruster: (low (K,), high (K,))."""
        return self._thrust_low.copy(), np.ones(self.n_thrusters)

    def validate_controls(self, thrust: np.ndarray | list, angle: np.ndarray | list,
                          n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Check normalised commands and broadcast them to (N, K); raises ValueError naming the field.

        thrust: s in [0, 1], or [-1, 1] for reversible thrusters in paper mode.
        angle: a in [0, 1], 0.5 straight ahead.
        """
        K = self.n_thrusters
        t_arr = np.asarray(thrust, dtype=float)
        a_arr = np.asarray(angle, dtype=float)
        # Fast path (one call per physics step in simulator loops): well-shaped, in-range commands
        # pass with two comparisons each; anything else goes through the detailed checks below,
        # which name the field. NaN fails both comparisons, so it takes the detailed path too.
        if (t_arr.ndim in (1, 2) and a_arr.ndim in (1, 2) and t_arr.shape[-1] == K and a_arr.shape[-1] == K
                and (t_arr >= self._thrust_low).all() and (t_arr <= 1.0).all()
                and (a_arr >= 0.0).all() and (a_arr <= 1.0).all()):
            t2 = t_arr.reshape(-1, K)
            a2 = a_arr.reshape(-1, K)
            if n is None or (t2.shape[0] == n and a2.shape[0] == n):
                return np.array(t2, dtype=float, order="C"), np.array(a2, dtype=float, order="C")
        return self._validate_slow(thrust, angle, n)

    def _validate_slow(self, thrust: np.ndarray | list, angle: np.ndarray | list,
                       n: int | None) -> tuple[np.ndarray, np.ndarray]:
        K = self.n_thrusters
        low, high = self.control_limits()
        out = []
        for name, value in (("thrust", thrust), ("angle", angle)):
            arr = np.asarray(value, dtype=float)
            if arr.ndim == 0 or arr.shape[-1] != K:
                raise ValueError(f"{name} must have {K} value(s) per vessel for {self.params.display_name}, "
                                 f"got shape {arr.shape}")
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be finite numbers, got {value!r}")
            lo, hi = (low, high) if name == "thrust" else (np.zeros(K), np.ones(K))
            bad = (arr < lo) | (arr > hi)
            if np.any(bad):
                k = int(np.argwhere(bad)[0][-1])
                raise ValueError(f"{name}[{k}] = {arr.reshape(-1, K)[:, k].tolist()} outside the allowed range "
                                 f"[{lo[k]:g}, {hi[k]:g}] for {self.params.display_name} in {self.mode} mode")
            arr2 = np.atleast_2d(arr)
            if n is not None:
                if arr2.shape[0] not in (1, n):
                    raise ValueError(f"{name} must have 1 or {n} rows, got {arr2.shape[0]}")
                arr2 = np.broadcast_to(arr2, (n, K))
            out.append(np.ascontiguousarray(arr2, dtype=float))
        return out[0], out[1]

    # ------------------------------------------------------------------ physics
    def _shallow(self, env: np.ndarray) -> np.ndarray:
        depth = env[:, _fossen.ENV_DEPTH]
        finite = np.isfinite(depth)
        if not finite.any():
            return np.ones(len(depth))
        ratio = np.where(finite, self.params.draft_m / np.where(finite, depth, 1.0), 0.0)
        if np.any(ratio > MAX_DRAFT_DEPTH_RATIO):
            warnings.warn(
                f"{self.params.display_name}: T/h = {ratio.max():.3f} > {MAX_DRAFT_DEPTH_RATIO} is outside the "
                f"shallow-water correction's validity; evaluated at T/h = {MAX_DRAFT_DEPTH_RATIO}",
                RuntimeWarning, stacklevel=3,
            )
        return np.array([blockage_factor(self.params.draft_m, h, self._shallow_k) for h in depth])

    def _packed(self, env: Disturbances, n: int) -> tuple[np.ndarray, np.ndarray]:
        cache = self._packed_cache
        if cache is not None and cache[0] is env and cache[1] == n:
            return cache[2], cache[3]
        packed = env.packed(n)
        shallow = self._shallow(packed)
        self._packed_cache = (env, n, packed, shallow)
        return packed, shallow

    def _prepare(self, x: np.ndarray, thrust: np.ndarray, angle: np.ndarray, env: Disturbances,
                 validate: bool = True):
        if x.ndim != 2 or x.shape[1] != self.state_size or x.dtype != np.float64:
            raise ValueError(f"x must be a float64 array of shape (N, {self.state_size}), got {x.shape} {x.dtype}")
        n = x.shape[0]
        if validate:
            thrust, angle = self.validate_controls(thrust, angle, n=n)
        cmd = np.ascontiguousarray(np.concatenate([thrust, angle], axis=1), dtype=np.float64)
        if cmd.shape != (n, 2 * self.n_thrusters):
            raise ValueError(f"thrust and angle must be ({n}, {self.n_thrusters}) arrays, got {cmd.shape}")
        packed, shallow = self._packed(env, n)
        return cmd, packed, shallow

    def derivatives(self, x: np.ndarray, thrust: np.ndarray, angle: np.ndarray, env: Disturbances = CALM,
                    t: float = 0.0) -> np.ndarray:
        """x_dot (N, state_size) at state x under commands (thrust, angle) and disturbances env."""
        cmd, packed, shallow = self._prepare(x, thrust, angle, env)
        out = np.zeros_like(x)
        derivatives_batch(self._model, np.ascontiguousarray(x), cmd, packed, self._M, self._Minv, self._damp,
                          self._thr, self._geo, self._coef, float(t), self._original, shallow, out)
        return out

    def nu_dot(self, x: np.ndarray, thrust: np.ndarray, angle: np.ndarray, env: Disturbances = CALM,
               t: float = 0.0) -> np.ndarray:
        """Body-frame acceleration nu_dot (N, 3): u_dot, v_dot (m/s^2), r_dot (rad/s^2)."""
        return self.derivatives(x, thrust, angle, env, t)[:, 3:6]

    def step(self, x: np.ndarray, thrust: np.ndarray, angle: np.ndarray, env: Disturbances = CALM,
             dt: float = 0.01, t: float = 0.0, nsteps: int = 1, integrator: str | None = None,
             validate: bool = True, out: np.ndarray | None = None) -> np.ndarray:
        """Advance the batch by `nsteps` fixed steps of `dt` seconds with constant commands.

        Returns a new array; `x` is left unchanged (also when a ValueError rejects the input).
        validate=False skips the range checks of the commands (for callers such as the Simulator
        that validated them when they were set); they must then be (N, K) arrays.
        out: a C-contiguous float64 array of x's shape to write the result into and return (it may
        be x itself: the state is then advanced in place, without copies).
        """
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be > 0 s, got {dt!r}")
        if int(nsteps) < 1:
            raise ValueError(f"nsteps must be >= 1, got {nsteps!r}")
        method = INTEGRATORS.get(integrator or self.integrator)
        if method is None:
            raise ValueError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {integrator!r}")
        cmd, packed, shallow = self._prepare(x, thrust, angle, env, validate)
        if out is None:
            out = np.array(x, dtype=np.float64, order="C", copy=True)
        else:
            if out.shape != x.shape or out.dtype != np.float64 or not out.flags.c_contiguous:
                raise ValueError(f"out must be a C-contiguous float64 array of shape {x.shape}")
            if out is not x:
                out[:] = x
        integrate_batch(self._model, method, out, cmd, packed, self._M, self._Minv, self._damp, self._thr,
                        self._geo, self._coef, float(t), float(dt), int(nsteps), self._original, shallow,
                        not (self._original and self._model == MODEL_FOSSEN))
        if self._model == MODEL_MARINER and self._original:
            out[:, 6 + self.n_thrusters:] = np.clip(cmd[:, self.n_thrusters:] - 0.5, -MAX_RUDDER_RAD, MAX_RUDDER_RAD)
        return out
