"""Shallow-water correction of the sway and yaw hydrodynamic derivatives.

The paper cites Clarke (1997) for shallow water, valid for T/h <= 0.8; ASVSim's code has no
shallow-water model at all (reference §5). asvsim uses a Kijima-type blockage factor

    f(T/h) = (1 - T/h) ** (-0.40 * C_b * B / T),

the leading term of Kijima, Nakiri, Tsutsui & Matsunaga (1990), "Prediction method of ship
manoeuvrability in deep and shallow waters", MARSIM & ICSM 90, for Y_v, applied to every sway and
yaw damping derivative (Kijima's own factors for Y_r, N_v, N_r have polynomial forms that we do
not reproduce). f = 1 in deep water (h -> inf), grows monotonically as h/T falls, and is only
evaluated for T/h <= 0.8: beyond that `shallow_water_factor` raises and the dynamics saturate
at 0.8 with a warning rather than extrapolate.
"""

from __future__ import annotations

import math

from ._jit import njit

MAX_DRAFT_DEPTH_RATIO = 0.8
"""Validity limit T/h of the correction."""


@njit
def shallow_exponent(block_coefficient: float, beam: float, draft: float) -> float:
    """The exponent k = 0.40 C_b B / T of the blockage factor."""
    return 0.40 * block_coefficient * beam / draft


@njit
def blockage_factor(draft: float, depth: float, exponent: float) -> float:
    """f(T/h) with T/h saturated at 0.8 (callers validate and warn); 1 for infinite depth."""
    if not depth < math.inf:
        return 1.0
    ratio = min(draft / depth, MAX_DRAFT_DEPTH_RATIO)
    return (1.0 - ratio) ** (-exponent)


def shallow_water_factor(draft: float, depth: float, block_coefficient: float, beam: float) -> float:
    """f(T/h) for one vessel; raises ValueError outside the validity range T/h <= 0.8."""
    if not depth > 0:
        raise ValueError(f"depth must be > 0 m (or inf for deep water), got {depth!r}")
    if draft / depth > MAX_DRAFT_DEPTH_RATIO:
        raise ValueError(
            f"depth {depth:.3f} m gives T/h = {draft / depth:.3f} > {MAX_DRAFT_DEPTH_RATIO}: outside the "
            f"validity of the shallow-water correction (depth must be >= {draft / MAX_DRAFT_DEPTH_RATIO:.3f} m)"
        )
    return blockage_factor(draft, depth, shallow_exponent(block_coefficient, beam, draft))
