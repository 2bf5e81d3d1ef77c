"""COLREG evaluation parameters: colav-simulator's published values, scaled by ship length.

Sources (facts and numbers only, no code carried over):
- [CS] NTNU's colav-simulator, `colav_simulator/config/evaluator.yaml` (NTNU-TTO/SFI-AutoShip-COLAV-simulator):
  the stage ranges, the passing distances (preferred, minimum, near miss, collision), the manoeuvre
  thresholds, the sector angles and the penalty weights, all for one length of ship (below).
- [W] Woerner, Benjamin, Novitzky, Leonard, "Quantifying protocol evaluation for autonomous collision
  avoidance", Autonomous Robots 43 (2019) 967-991: the stage concept (stage 2: rules apply; stage 3:
  the give-way vessel must act; stage 4: the stand-on vessel may act), the penalty structure.
- [M] Minne, "Automatic testing of maritime collision avoidance methods with sensor fusion", MSc thesis
  NTNU 2017, as used in NTNU's AutoVerification evaluator: the stand-on port-turn weight (0.7), the
  note that stage 4 is "usually four ship lengths".
- [R] COLREG 1972, Rules 8, 9, 13-17: the 22.5 deg abaft the beam sector (Rule 13(b)), "readily apparent"
  action (Rule 8(b)).

Length scaling (project rule): [CS]'s distances are for one reference length, taken as
`REFERENCE_LENGTH_M` = 50 m = stage-4 range / 4 ([M]: stage 4 is about four ship lengths). For a pair of
ships the distances scale with `max(L_own, L_target) / REFERENCE_LENGTH_M` (so both ships of a pair use the
same thresholds), speeds with the square root of that ratio (Froude similarity). Angles and weights do not
scale. The Mariner (160.9 m) gets 3.22 x the published distances, MilliAmpere (5 m) 0.1 x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from functools import lru_cache

from asvsim.colreg._checks import finite_float

REFERENCE_LENGTH_M = 50.0
"""Ship length (m) for which the [CS] distances hold: its stage-4 range 200 m / 4 ship lengths ([M])."""

DISTANCE_FIELDS = ("r_colregs_2_m", "r_colregs_3_m", "r_colregs_4_m", "r_pref_m", "r_min_m", "r_nm_m", "r_col_m",
                   "r_risk_m")
SPEED_FIELDS = ("delta_speed_app_mps",)
WEIGHT_FIELDS = ("gamma_min", "gamma_nm", "gamma_col", "gamma_ahead_ot", "gamma_ahead_cr", "gamma_ho_sts",
                 "gamma_ho_nsm", "gamma_so_delta_chi", "gamma_so_delta_u_up", "gamma_so_delta_u_down",
                 "gamma_so_port", "gamma_so_safety", "gamma_cr_port")


@dataclass(frozen=True, kw_only=True)
class ColregParams:
    """Thresholds and weights of the rule monitor and of COLREG-reactive ships (SI units: m, rad, m/s).

    Every default is [CS]'s value at `length_m` = 50 m unless its note says otherwise; use `scaled(L)` or
    `for_pair(L_own, L_target)` for other ships.

    Attributes:
        length_m: ship length the distances below hold for (m).
        r_colregs_2_m: stage-2 range, rules apply inside it: the encounter range (m) [CS r_colregs_2_max 2500].
        r_colregs_3_m: stage-3 range, the give-way vessel must have acted (m) [CS r_colregs_3_max 1100].
        r_colregs_4_m: stage-4 range, action by the stand-on vessel is allowed (m) [CS r_colregs_4_max 200].
        r_pref_m: preferred passing distance (m) [CS r_pref 190].
        r_min_m: minimum acceptable passing distance at CPA (m) [CS r_min_cpa 100].
        r_nm_m: near-miss distance (m) [CS r_nm 50].
        r_col_m: distance at which a collision most likely occurs (m) [CS r_col_cpa 30].
        r_risk_m: predicted CPA below which a risk of collision exists and an encounter starts (m)
            (project choice: = r_pref, the distance a compliant ship passes at).
        delta_course_app_rad: course change readily apparent to others (rad) [CS delta_course_app 30 deg].
        delta_speed_app_mps: speed change readily apparent to others (m/s) [CS delta_speed_app 5].
        delta_speed_red_app: speed reduction readily apparent, relative to the speed at the start [CS 0.5].
        delta_course_md_rad: smallest course change counted as a manoeuvre (rad) [CS delta_course_md 2 deg].
        delta_speed_md: smallest speed change counted as a manoeuvre, relative to the start speed [CS 0.2].
        theta_ot_rad: overtaking: the overtaker's relative bearing of the other within +-this (rad)
            [CS theta_critical_ot 45 deg].
        theta_ho_rad: head-on: both relative bearings within +-this (rad) [CS theta_critical_ho 13 deg].
        theta_cr_rad: crossing give-way sector starts this far off the bow (negative: to port) (rad)
            [CS theta_critical_cr -10 deg].
        theta_ot_min_rad, theta_ot_max_rad: stern sector, more than 22.5 deg abaft the beam (rad)
            [CS theta_ot_min 112.5, theta_ot_max 247.5 deg; R Rule 13(b)].
        theta_sm_lim_rad: course change to starboard that counts as a starboard manoeuvre (rad)
            [CS theta_sm_lim 10 deg].
        alpha_ahead_cr_min_rad, alpha_ahead_cr_max_rad: own's bearing from the target at CPA that counts as
            passing ahead of it in a crossing (rad) [CS alpha_ahead_cr_min -25, alpha_ahead_cr_max 165 deg].
        alpha_ahead_ot_absmax_rad: the same for overtaking, +-this (rad) [CS alpha_ahead_ot_absmax 45 deg].
        gamma_min, gamma_nm, gamma_col: safety-score weights below r_pref, r_min, r_nm [CS 0.2, 0.3, 0.5].
        gamma_ahead_ot, gamma_ahead_cr: passing ahead in overtaking / crossing [CS 0.3, 0.5].
        gamma_ho_sts, gamma_ho_nsm: head-on starboard-to-starboard passing / non-starboard manoeuvre
            [CS 0.6, 0.4].
        gamma_so_delta_chi, gamma_so_delta_u_up, gamma_so_delta_u_down: stand-on course change, speed
            increase, speed decrease [CS 0.5, 0.25, 0.25].
        gamma_so_port: stand-on turning to port for a ship on its port side (Rule 17(c)) [M 0.7].
        gamma_so_safety: weight of the safety score in the stand-on score (Rule 17(b)) [M 0.6].
        gamma_cr_port: give-way in a crossing turning to port (project choice 0.3; no published value).
        give_way_max_course_change_rad: largest starboard course change a reactive ship makes (rad)
            (project choice 90 deg).
        give_way_step_rad: step of the reactive ship's search over course changes (rad) (project choice 5 deg).
    """

    length_m: float = REFERENCE_LENGTH_M
    r_colregs_2_m: float = 2500.0
    r_colregs_3_m: float = 1100.0
    r_colregs_4_m: float = 200.0
    r_pref_m: float = 190.0
    r_min_m: float = 100.0
    r_nm_m: float = 50.0
    r_col_m: float = 30.0
    r_risk_m: float = 190.0
    delta_course_app_rad: float = math.radians(30.0)
    delta_speed_app_mps: float = 5.0
    delta_speed_red_app: float = 0.5
    delta_course_md_rad: float = math.radians(2.0)
    delta_speed_md: float = 0.2
    theta_ot_rad: float = math.radians(45.0)
    theta_ho_rad: float = math.radians(13.0)
    theta_cr_rad: float = math.radians(-10.0)
    theta_ot_min_rad: float = math.radians(112.5)
    theta_ot_max_rad: float = math.radians(247.5)
    theta_sm_lim_rad: float = math.radians(10.0)
    alpha_ahead_cr_min_rad: float = math.radians(-25.0)
    alpha_ahead_cr_max_rad: float = math.radians(165.0)
    alpha_ahead_ot_absmax_rad: float = math.radians(45.0)
    gamma_min: float = 0.2
    gamma_nm: float = 0.3
    gamma_col: float = 0.5
    gamma_ahead_ot: float = 0.3
    gamma_ahead_cr: float = 0.5
    gamma_ho_sts: float = 0.6
    gamma_ho_nsm: float = 0.4
    gamma_so_delta_chi: float = 0.5
    gamma_so_delta_u_up: float = 0.25
    gamma_so_delta_u_down: float = 0.25
    gamma_so_port: float = 0.7
    gamma_so_safety: float = 0.6
    gamma_cr_port: float = 0.3
    give_way_max_course_change_rad: float = math.radians(90.0)
    give_way_step_rad: float = math.radians(5.0)

    def __post_init__(self) -> None:
        problems = []
        for f in fields(self):
            try:
                finite_float(getattr(self, f.name), f.name)
            except ValueError as err:
                problems.append(str(err))
        if problems:
            raise ValueError("; ".join(problems))
        for name in (*DISTANCE_FIELDS, "length_m", "delta_speed_app_mps", "delta_course_app_rad",
                     "give_way_max_course_change_rad", "give_way_step_rad"):
            if getattr(self, name) <= 0.0:
                problems.append(f"{name} must be > 0, got {getattr(self, name)}")
        if not self.r_col_m < self.r_nm_m < self.r_min_m < self.r_pref_m:
            problems.append("distances must satisfy r_col_m < r_nm_m < r_min_m < r_pref_m")
        if not self.r_colregs_4_m < self.r_colregs_3_m < self.r_colregs_2_m:
            problems.append("stage ranges must satisfy r_colregs_4_m < r_colregs_3_m < r_colregs_2_m")
        for name in (*WEIGHT_FIELDS, "delta_speed_red_app", "delta_speed_md"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                problems.append(f"{name} must be in [0, 1], got {getattr(self, name)}")
        if abs(self.gamma_min + self.gamma_nm + self.gamma_col - 1.0) > 1e-9:
            problems.append("gamma_min + gamma_nm + gamma_col must be 1")
        if not 0.0 < self.theta_ot_min_rad < math.pi < self.theta_ot_max_rad < 2.0 * math.pi:
            problems.append("theta_ot_min_rad and theta_ot_max_rad must satisfy 0 < min < pi < max < 2 pi")
        if problems:
            raise ValueError("ColregParams: " + "; ".join(problems))

    def scaled(self, length_m: float) -> ColregParams:
        """These parameters for a ship of `length_m` (m).

        Distances x k, speeds x sqrt(k), k = length_m / self.length_m; angles and weights unchanged.
        Cached per (parameters, length): planners, the monitor and reactive ships ask every step.
        """
        return _scaled(self, finite_float(length_m, "length_m", positive=True))

    def for_pair(self, length_own_m: float, length_target_m: float) -> ColregParams:
        """The parameters for an encounter of two ships: scaled to the longer of the two (m).

        Kept per (own, target) length on this instance: planners, the monitor and reactive ships ask
        for every pair every step, and the `scaled` cache hashes every field.
        """
        cache: dict[tuple[float, float], ColregParams] | None = self.__dict__.get("_pair_cache")
        if cache is None:
            cache = {}
            object.__setattr__(self, "_pair_cache", cache)
        if type(length_own_m) is float and type(length_target_m) is float:  # others are checked first
            hit = cache.get((length_own_m, length_target_m))
            if hit is not None:
                return hit
        a = finite_float(length_own_m, "length_own_m", positive=True)
        b = finite_float(length_target_m, "length_target_m", positive=True)
        out = self.scaled(max(a, b))
        if len(cache) < 1024:
            cache[(a, b)] = out
        return out


@lru_cache(maxsize=1024)
def _scaled(params: ColregParams, length: float) -> ColregParams:
    k = length / params.length_m
    changes: dict[str, float] = {name: getattr(params, name) * k for name in DISTANCE_FIELDS}
    changes.update({name: getattr(params, name) * math.sqrt(k) for name in SPEED_FIELDS})
    return replace(params, length_m=length, **changes)
