"""Vessel parameters as frozen dataclasses (SI units, body frame at the centre of gravity).

Symbols follow Fossen (2021), *Handbook of Marine Craft Hydrodynamics and Motion Control*:
M is the 3x3 surge/sway/yaw mass matrix (rigid body plus added mass), the damping coefficients
are the X/Y/N derivatives of the original ASVSim code (reference §2.2), and each thruster is one
column of B(theta) in the paper's eq. (4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

ModelKind = Literal["fossen", "mariner"]

DAMPING_FIELDS = (
    "X_u", "X_uu", "X_uuu",
    "Y_v", "Y_vv", "Y_rv", "Y_vvv", "Y_r", "Y_vr", "Y_rr",
    "N_v", "N_vv", "N_rv", "N_r", "N_vr", "N_rr", "N_rrr",
)
"""Coefficients of D(nu_r) (reference §2.2). `Y_rv` is Y_|r|v, `Y_vr` is Y_|v|r, and so on."""

MARINER_FIELDS = (
    "m", "Iz", "xG", "X_udot", "Y_vdot", "Y_rdot", "N_vdot", "N_rdot",
    "X_u", "X_uu", "X_uuu", "X_vv", "X_rr", "X_rv", "X_dd", "X_udd", "X_vd", "X_uvd",
    "Y_v", "Y_r", "Y_vvv", "Y_vvr", "Y_vu", "Y_ru", "Y_d", "Y_ddd", "Y_ud", "Y_uud",
    "Y_vdd", "Y_vvd", "Y0", "Y0u", "Y0uu",
    "N_v", "N_r", "N_vvv", "N_vvr", "N_vu", "N_ru", "N_d", "N_ddd", "N_ud", "N_uud",
    "N_vdd", "N_vvd", "N0", "N0u", "N0uu",
)
"""Nondimensional (prime-system) coefficients of the MSS mariner.m model (reference §1.4)."""


@dataclass(frozen=True, kw_only=True)
class ThrusterParams:
    """One thruster or rudder-propeller unit.

    Attributes:
        x_m, y_m: position from the centre of gravity in the body frame (x forward, y starboard), m.
        max_thrust_n: thrust at normalised command s = 1, N (> 0).
        min_thrust_n: thrust at s = -1, N (<= 0; 0 means no reverse thrust).
        max_angle_rad: angle limit theta_max, rad; theta = (a - 0.5)*2*theta_max. 0 = fixed,
            pi = full azimuth, anything between = rudder-limited.
        tau_thrust_s, tau_angle_s: first-order actuator filter time constants, s.
    """

    x_m: float
    y_m: float
    max_thrust_n: float
    min_thrust_n: float = 0.0
    max_angle_rad: float = 0.0
    tau_thrust_s: float = 2.0
    tau_angle_s: float = 0.5

    def __post_init__(self) -> None:
        checks = {
            "max_thrust_n": (self.max_thrust_n > 0, "> 0"),
            "min_thrust_n": (self.min_thrust_n <= 0, "<= 0"),
            "max_angle_rad": (0 <= self.max_angle_rad <= math.pi, "in [0, pi]"),
            "tau_thrust_s": (self.tau_thrust_s > 0, "> 0"),
            "tau_angle_s": (self.tau_angle_s > 0, "> 0"),
        }
        for name, value in (("x_m", self.x_m), ("y_m", self.y_m)):
            if not math.isfinite(value):
                raise ValueError(f"thruster {name} must be a finite number, got {value!r}")
        for name, (ok, allowed) in checks.items():
            value = getattr(self, name)
            if not (math.isfinite(value) and ok):
                raise ValueError(f"thruster {name} must be {allowed}, got {value!r}")

    @property
    def reversible(self) -> bool:
        """True when the unit can produce negative (astern) thrust."""
        return self.min_thrust_n < 0


@dataclass(frozen=True, kw_only=True)
class WindParams:
    """Wind-load data (Fossen 2021 §10.1, coefficient shapes fitted to Isherwood 1972).

    X_w = q*C_X*A_F, Y_w = q*C_Y*A_L, N_w = q*C_N*A_L*L with q = 0.5*rho_a*V_rw**2 and
    C_X = -c_x*cos(g), C_Y = -c_y*sin(g), C_N = -c_n*sin(2g), g the angle the apparent wind comes
    from, measured from the bow (positive from starboard).

    Attributes:
        frontal_area_m2: A_F, projected area above water seen from ahead, m^2.
        lateral_area_m2: A_L, projected area above water seen from the side, m^2.
        c_x, c_y, c_n: coefficient amplitudes (Fossen's ranges 0.50-0.90, 0.70-0.95, 0.05-0.20).
    """

    frontal_area_m2: float
    lateral_area_m2: float
    c_x: float = 0.70
    c_y: float = 0.80
    c_n: float = 0.10


@dataclass(frozen=True, kw_only=True)
class VesselParams:
    """A vessel model: geometry, mass, hydrodynamic coefficients and thrusters.

    Attributes:
        name: registry name (lower case).
        display_name: human-readable name, e.g. "MilliAmpere".
        model: "fossen" (M, C(nu_r), D(nu_r) of reference §2) or "mariner" (MSS mariner.m).
        length_m, beam_m, draft_m: main dimensions, m.
        block_coefficient: C_b (used by the shallow-water correction).
        mass_matrix: M (3x3, surge/sway/yaw), kg and kg m^2 (fossen only).
        damping: the DAMPING_FIELDS coefficients (fossen only).
        mariner: the MARINER_FIELDS coefficients (mariner only, nondimensional).
        design_speed_mps: service speed U0, m/s.
        thrusters: thruster units, in command order.
        wind: wind-load data.
        sources: citations for the numbers.
    """

    name: str
    display_name: str
    model: ModelKind
    length_m: float
    beam_m: float
    draft_m: float
    block_coefficient: float
    design_speed_mps: float
    thrusters: tuple[ThrusterParams, ...]
    wind: WindParams
    mass_matrix: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    damping: dict[str, float] = field(default_factory=dict)
    mariner: dict[str, float] = field(default_factory=dict)
    sources: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.model not in ("fossen", "mariner"):
            raise ValueError(f"model must be 'fossen' or 'mariner', got {self.model!r}")
        for name in ("length_m", "beam_m", "draft_m", "block_coefficient"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be > 0, got {value!r}")
        if not self.thrusters:
            raise ValueError("thrusters must list at least one thruster")
        if self.model == "fossen":
            M = np.asarray(self.mass_matrix, dtype=float)
            if M.shape != (3, 3) or not np.all(np.isfinite(M)):
                raise ValueError("mass_matrix must be a finite 3x3 matrix")
            if np.linalg.det(M) <= 0 or M[0, 0] <= 0 or M[1, 1] <= 0 or M[2, 2] <= 0:
                raise ValueError("mass_matrix must be invertible with positive diagonal")
            missing = [k for k in DAMPING_FIELDS if k not in self.damping]
            if missing:
                raise ValueError(f"damping is missing {', '.join(missing)}")
            object.__setattr__(self, "mass_matrix", M)
        else:
            missing = [k for k in MARINER_FIELDS if k not in self.mariner]
            if missing:
                raise ValueError(f"mariner is missing {', '.join(missing)}")

    @property
    def n_thrusters(self) -> int:
        """Number of thruster units K."""
        return len(self.thrusters)
