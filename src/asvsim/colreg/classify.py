"""Encounter classification (COLREG Rules 13-15) from own and target states.

Sectors (beta: the target's relative bearing from own bow; alpha: own's relative bearing from the
target's bow; both rad, read in [0, 2 pi) or wrapped to (-pi, pi] as noted; defaults from
`ColregParams`, i.e. colav-simulator's evaluator.yaml [CS]), tested in this order:

1. gate: an encounter exists only when range <= r_colregs_2_m (stage 2 [W]), TCPA > 0 (closing) and
   the predicted CPA < r_risk_m; otherwise `SAFE`.
2. `OVERTAKEN` (own is being overtaken, stand-on by Rule 13/17): beta in (theta_ot_min, theta_ot_max) =
   (112.5, 247.5) deg, i.e. the target comes up from more than 22.5 deg abaft own beam [R 13(b)], and
   |alpha| < theta_ot (45 deg [CS theta_critical_ot]): the target heads roughly at own.
3. `OVERTAKING` (own overtakes, keeps out of the way by Rule 13): the mirror: alpha in (112.5, 247.5)
   deg and |beta| < 45 deg.
4. `HEAD_ON` (Rule 14): |beta| < theta_ho and |alpha| < theta_ho, theta_ho = 13 deg [CS
   theta_critical_ho]: each sees the other ahead or nearly ahead, so the courses are reciprocal within
   26 deg (course difference >= 154 deg).
5. `CROSSING_GIVE_WAY` (Rule 15/16): beta (wrapped) in [theta_cr, theta_ot_min] = [-10, 112.5] deg:
   the target on own starboard side, from 10 deg on the port bow [CS theta_critical_cr] to 22.5 deg
   abaft the starboard beam (exactly 22.5 deg abaft is not "more than" [R 13(b)]: crossing).
6. `CROSSING_STAND_ON` (Rule 15/17): every other closing geometry: the target on own port side,
   beta in (247.5, 350) deg, or in own stern sector without heading at own (it is then the burdened
   ship by Rule 13 or 15, own stands on).

The speed of the ships plays no part beyond the gate (TCPA > 0 means the ranges close). Headings psi
give the bearings (what a lookout sees); velocities give CPA and TCPA.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from asvsim.colreg.geometry import cpa_tcpa, pair_cpa_tcpa, range_m, relative_bearing, wrap_2pi_one, wrap_pi
from asvsim.colreg.params import ColregParams
from asvsim.colreg.track import ShipTrack, relative_velocity

_TWO_PI = 2.0 * math.pi


class Encounter(IntEnum):
    """Own ship's role in an encounter with one target."""

    SAFE = 0
    HEAD_ON = 1
    OVERTAKING = 2
    OVERTAKEN = 3
    CROSSING_GIVE_WAY = 4
    CROSSING_STAND_ON = 5

    @property
    def give_way(self) -> bool:
        """True when own ship must keep out of the way (head-on counts: both ships act, Rule 14)."""
        return self in (Encounter.HEAD_ON, Encounter.OVERTAKING, Encounter.CROSSING_GIVE_WAY)

    @property
    def stand_on(self) -> bool:
        """True when own ship must keep its course and speed (Rule 17)."""
        return self in (Encounter.OVERTAKEN, Encounter.CROSSING_STAND_ON)


def sector(beta: ArrayLike, alpha: ArrayLike, params: ColregParams) -> NDArray[np.int64]:
    """Encounter codes (`Encounter` values) from the bearings alone, without the range/CPA gate (steps 2-6).

    Args:
        beta: the target's relative bearing from own bow (rad, any wrapping), (...).
        alpha: own's relative bearing from the target's bow (rad, any wrapping), broadcast with beta.
        params: sector angles.
    """
    b = np.mod(np.asarray(beta, dtype=np.float64), 2.0 * np.pi)
    a = np.mod(np.asarray(alpha, dtype=np.float64), 2.0 * np.pi)
    b, a = np.broadcast_arrays(b, a)
    b180, a180 = wrap_pi(b), wrap_pi(a)
    p = params
    in_stern_b = (b > p.theta_ot_min_rad) & (b < p.theta_ot_max_rad)
    in_stern_a = (a > p.theta_ot_min_rad) & (a < p.theta_ot_max_rad)
    out = np.full(b.shape, int(Encounter.CROSSING_STAND_ON), dtype=np.int64)
    give_way = (b180 >= p.theta_cr_rad) & (b180 <= p.theta_ot_min_rad)
    out[give_way] = int(Encounter.CROSSING_GIVE_WAY)
    head_on = (np.abs(b180) < p.theta_ho_rad) & (np.abs(a180) < p.theta_ho_rad)
    out[head_on] = int(Encounter.HEAD_ON)
    out[in_stern_a & (np.abs(b180) < p.theta_ot_rad)] = int(Encounter.OVERTAKING)
    out[in_stern_b & (np.abs(a180) < p.theta_ot_rad)] = int(Encounter.OVERTAKEN)
    return out


def classify(
    p_own: ArrayLike,
    psi_own: ArrayLike,
    v_own: ArrayLike,
    p_tgt: ArrayLike,
    psi_tgt: ArrayLike,
    v_tgt: ArrayLike,
    params: ColregParams,
) -> NDArray[np.int64]:
    """Encounter codes of own against targets (batched; leading axes broadcast).

    Args:
        p_own, p_tgt: positions (..., 2) [x_n, y_n], m, world NED.
        psi_own, psi_tgt: headings (...), rad clockwise from north.
        v_own, v_tgt: velocities over ground (..., 2) [v_n, v_e], m/s.
        params: thresholds (already scaled to the pair, see `ColregParams.for_pair`).

    Returns:
        int64 array of `Encounter` values, the broadcast leading shape.
    """
    cpa, tcpa = cpa_tcpa(p_own, v_own, p_tgt, v_tgt)
    rng = range_m(p_own, p_tgt)
    beta = relative_bearing(p_own, psi_own, p_tgt)
    alpha = relative_bearing(p_tgt, psi_tgt, p_own)
    codes = sector(beta, alpha, params)
    gate = (rng <= params.r_colregs_2_m) & (tcpa > 0.0) & (cpa < params.r_risk_m)
    return np.where(gate, codes, int(Encounter.SAFE))


def classify_one(
    p_own: ArrayLike,
    psi_own: float,
    v_own: ArrayLike,
    p_tgt: ArrayLike,
    psi_tgt: float,
    v_tgt: ArrayLike,
    params: ColregParams,
) -> Encounter:
    """`classify` for one pair, as an `Encounter`."""
    return Encounter(int(classify(p_own, psi_own, v_own, p_tgt, psi_tgt, v_tgt, params)))


def classify_tracks(own: ShipTrack, target: ShipTrack, params: ColregParams) -> Encounter:
    """`classify` of one pair of `ShipTrack`s in scalar arithmetic (planners ask for every target each plan).

    The same gate and sectors as `classify` (module docstring), without the array machinery; `params`
    already scaled to the pair. Velocities from sog and cog, bearings from the headings.
    """
    dx, dy = target.x_n - own.x_n, target.y_n - own.y_n
    rng = math.hypot(dx, dy)
    if rng > params.r_colregs_2_m:
        return Encounter.SAFE
    cpa, tcpa = pair_cpa_tcpa(dx, dy, *relative_velocity(own, target))
    if tcpa <= 0.0 or cpa >= params.r_risk_m:
        return Encounter.SAFE
    b = wrap_2pi_one(wrap_2pi_one(math.atan2(dy, dx)) - own.psi)
    a = wrap_2pi_one(wrap_2pi_one(math.atan2(-dy, -dx)) - target.psi)
    return sector_of(b, a, params)


def sector_of(beta: float, alpha: float, params: ColregParams) -> Encounter:
    """`sector` of one pair of bearings (rad, in [0, 2 pi)), in scalar arithmetic."""
    b, a = beta, alpha
    b180, a180 = math.pi - (math.pi - b) % _TWO_PI, math.pi - (math.pi - a) % _TWO_PI
    p = params
    if p.theta_ot_min_rad < b < p.theta_ot_max_rad and abs(a180) < p.theta_ot_rad:
        return Encounter.OVERTAKEN
    if p.theta_ot_min_rad < a < p.theta_ot_max_rad and abs(b180) < p.theta_ot_rad:
        return Encounter.OVERTAKING
    if abs(b180) < p.theta_ho_rad and abs(a180) < p.theta_ho_rad:
        return Encounter.HEAD_ON
    if p.theta_cr_rad <= b180 <= p.theta_ot_min_rad:
        return Encounter.CROSSING_GIVE_WAY
    return Encounter.CROSSING_STAND_ON
