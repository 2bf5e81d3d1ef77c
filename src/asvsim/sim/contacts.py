"""Contact tests of the world core: the exact per-step test with its response, and the screen.

`detect_contacts(core, b, before)` runs after every physics step of world b: per vessel, static
objects (through a clearance budget: a hull whose centre was `budget` metres further from every
obstacle than its radius cannot touch one before moving that far), then traffic, other vessels and
the bottom; a contact is latched in `core.info` / `core.hit`, and with the "stop" response the
vessel goes back to its pose before the step (`before`) with zero velocity.

`screen_contacts(core, worlds, x0, steps0, k)` decides, after k steps integrated in one call,
which worlds might have touched something (conservatively: the clearance budget or the distance
from the start point, traffic and vessel reach including their travel and a margin); only those
are re-run step by step, so the result equals stepping one physics step at a time.

Frames and units: world NED, metres, seconds.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, cast

import numpy as np
import shapely
from shapely.geometry import Polygon

from asvsim.sim.traffic_kernels import traffic_near
from asvsim.sim.types import CollisionInfo
from asvsim.world.collision import Contact, footprint_contact, grounding_contact
from asvsim.world.scene import SemanticClass

if TYPE_CHECKING:
    from asvsim.sim.core import VesselSlot, WorldCore

_MARGIN_M = 1.0  # extra reach of the screen (path curvature within a chunk)


def screen_contacts(
    core: WorldCore, worlds: np.ndarray, x0: np.ndarray, steps0: np.ndarray, k: int, traffic0: np.ndarray | None = None
) -> np.ndarray:
    """Worlds of `worlds` that might have touched something during the last k steps.

    `traffic0`: (n, T, 3) traffic poses of `worlds` before the k steps, needed when some traffic is
    integrated (guided or model ships, whose `traffic_poses` are their present state); None: the
    poses at `steps0` from the plans. Integrated ships' reach includes the distance they sailed.
    """
    V = core.n_vessels
    rows = (worlds[:, None] * V + np.arange(V)[None, :]).ravel()
    p0, p1 = x0[rows, 0:2], core.x[rows, 0:2]
    travel = np.hypot(p1[:, 0] - p0[:, 0], p1[:, 1] - p0[:, 1])
    radius = core.radius[rows]
    near = np.zeros(len(rows), bool)
    # static world: the clearance budget, else the distance from the start point
    budget = np.array(core.budget)[rows]
    moved = np.hypot(p1[:, 0] - np.array(core.last_x)[rows], p1[:, 1] - np.array(core.last_y)[rows])
    ok = budget - moved - _MARGIN_M > 0.0
    need = np.flatnonzero(~ok)
    if len(need):
        geoms = [core.clear_geom[int(s)] for s in rows[need]]
        have = np.array([g is not None for g in geoms])
        clear = np.full(len(need), math.inf)
        if have.any():
            gi = np.array([g for g in geoms if g is not None], dtype=object)
            clear[have] = shapely.distance(gi, shapely.points(p0[need[have]]))
        clear = clear - radius[need]
        fine = clear - travel[need] - _MARGIN_M > 0.05
        budget[need[fine]] = clear[fine] - travel[need[fine]]
        near[need[~fine]] = True
    budget[ok] -= moved[ok]
    for row, bud, x, y in zip(rows.tolist(), budget.tolist(), p1[:, 0].tolist(), p1[:, 1].tolist(), strict=True):
        core.budget[row], core.last_x[row], core.last_y[row] = bud, x, y
    # traffic
    tr = core.traffic_arrays()
    if tr["valid"].shape[1]:
        start = traffic0 if traffic0 is not None else core.traffic_poses(worlds, steps0[worlds] * core.physics_dt)
        end = core.traffic_poses(worlds, core.steps[worlds] * core.physics_dt)
        near |= traffic_near(np.ascontiguousarray(p0), np.ascontiguousarray(p1), radius, travel, start, end,
                             tr["speed"][worlds], tr["radius"][worlds], tr["valid"][worlds], V,
                             k * core.physics_dt, _MARGIN_M)  # fmt: skip
    # other vessels of the same world
    if V > 1:
        n = len(worlds)
        q0, q1 = p0.reshape(n, V, 2), p1.reshape(n, V, 2)
        r = radius.reshape(n, V)
        tv = travel.reshape(n, V)
        reach = r[:, :, None] + r[:, None, :] + tv[:, :, None] + tv[:, None, :] + _MARGIN_M
        off = ~np.eye(V, dtype=bool)[None]
        for q in (q0, q1):
            d = np.hypot(q[:, :, None, 0] - q[:, None, :, 0], q[:, :, None, 1] - q[:, None, :, 1])
            near |= np.any((d < reach) & off, axis=2).ravel()
    return worlds[np.any(near.reshape(len(worlds), V), axis=1)]


def detect_contacts(core: WorldCore, b: int, before: np.ndarray) -> None:
    """The per-step contact test of world b (after a step from `before`), with the response."""
    V = core.n_vessels
    w = core.worlds[b]
    assert w is not None
    t = core.time_s(b)
    base = b * V
    slots = cast("list[VesselSlot]", core.vessels[b])  # every slot has a model once the world steps
    poses = [core.x[base + v, 0:3] for v in range(V)]  # views: a response is seen by later vessels
    hulls: dict[int, np.ndarray] = {}

    def hull(v: int) -> np.ndarray:
        if v not in hulls:
            hulls[v] = slots[v].hull(poses[v])
        return hulls[v]

    traffic_now = [(o, core.traffic_pose(b, o, t) if o.motion in ("model", "guided") else o.pose_at(t))
                   for o in core.traffic[b]]
    ids: dict[str, int] | None = None
    deep = w.const_depth is not None
    for v in range(V):
        s = base + v
        vs = slots[v]
        contact: Contact | None = None
        # Static world, broad phase: a vessel whose centre was `budget` metres further from
        # every obstacle than its hull radius cannot touch one before moving that far.
        pos = poses[v][:2]
        px, py = float(pos[0]), float(pos[1])
        moved = math.hypot(px - core.last_x[s], py - core.last_y[s])
        core.last_x[s], core.last_y[s] = px, py
        budget = core.budget[s] - moved
        if budget <= 0.0:
            clear = w.collider.clearance(pos, vs.air_draft_m, vs.draft_m) - vs.radius_m
            if clear > 0.05:
                budget = clear
            else:
                budget = 0.0
                contact = w.collider.check(hull(v), vs.air_draft_m, vs.draft_m)
        core.budget[s] = budget
        hull_poly = None
        for o, eta_o in traffic_now:
            if contact is not None:
                break
            r_o = 0.5 * math.hypot(o.length_m, o.beam_m)
            if math.hypot(eta_o[0] - pos[0], eta_o[1] - pos[1]) > vs.radius_m + r_o:
                continue
            ids = ids or core.dynamic_ids(b)
            hull_poly = hull_poly or Polygon(hull(v))
            other = Polygon(o.footprint_at_pose(eta_o))
            contact = footprint_contact(hull(v), other, o.name, ids[o.name], o.semantic, hull_poly)
        for m in range(V):
            if contact is not None:
                break
            if m == v or math.hypot(*(poses[m][:2] - pos)) > vs.radius_m + slots[m].radius_m:
                continue
            ids = ids or core.dynamic_ids(b)
            hull_poly = hull_poly or Polygon(hull(v))
            name = core.vessel_names[m]
            contact = footprint_contact(hull(v), Polygon(hull(m)), name, ids[name], SemanticClass.VESSEL,
                                        hull_poly)  # fmt: skip
        if contact is None and not (deep and float(w.const_depth) >= vs.draft_m):  # type: ignore[arg-type]
            contact = grounding_contact(w.scene, hull(v), pos, vs.draft_m)
        if contact is None:
            continue
        prev = core.info[s]
        core.info[s] = CollisionInfo(
            True, contact.object_name, contact.object_id, contact.semantic, contact.position_n,
            contact.normal_n, contact.penetration_m, t, prev.collision_count + 1,
        )  # fmt: skip
        core.hit[s] = True
        if core.collision_response == "stop":
            core.x[s, 0:3] = before[s, 0:3]
            core.x[s, 3:6] = 0.0
            core.budget[s] = 0.0
