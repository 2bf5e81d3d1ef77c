"""The JSON text of a frame as `McapSink` writes it: `codec.frame_json_text`'s text, made faster.

A run's frames repeat most hulls (buoys, moored traffic, a vessel at rest); `FrameSampler` hands
the same `SceneObject` for a hull whose pose did not change, so the text of each hull is kept by
the object itself (no key to build from its footprint) and only moved hulls are written again. A
moved hull's text is its footprint's numbers between the text before and after them, which stays
the same while the hull's id, name, class, z range and being static do (`hull_text_parts`).
"""

from __future__ import annotations

import json
from functools import lru_cache
from typing import Any

import numpy as np

from asvsim.viz.frame import FrameInputs
from asvsim.world.scene import SceneObject


def _list(a: Any) -> Any:
    return None if a is None else np.asarray(a, float).tolist()


def hull_text(o: SceneObject) -> str:
    """The JSON text of one hull (`codec` keys and order)."""
    return json.dumps({
        "id": int(o.instance_id),
        "name": o.name,
        "semantic": int(o.semantic),
        "footprint_n": _list(o.footprint_n),
        "holes_n": [_list(h) for h in o.holes_n],
        "z_top": float(o.z_top),
        "z_bottom": float(o.z_bottom),
        "static": bool(o.static),
    })  # fmt: skip


@lru_cache(maxsize=256)
def hull_text_parts(
    ident: int, name: str, semantic: int, z_top: float, z_bottom: float, static: bool
) -> tuple[str, str]:
    """`hull_text` of a hull without holes before and after its footprint's list (`codec` keys and order)."""
    head = json.dumps({"id": ident, "name": name, "semantic": semantic})
    tail = json.dumps({"holes_n": [], "z_top": z_top, "z_bottom": z_bottom, "static": static})
    return head[:-1] + ', "footprint_n": ', ", " + tail[1:]


@lru_cache(maxsize=64)
def _pairs_format(n: int) -> str:
    """A %-format of n (x, y) pairs as `json` writes a list of them: [[x, y], [x, y], ...]."""
    return "[[" + "], [".join(["%r, %r"] * n) + "]]"


def points_text(points: np.ndarray) -> str | None:
    """`json.dumps(points.tolist())` of (P >= 1, 2) finite float64 points; None for any other array.

    The numbers are Python floats (`tolist`), so %r writes them as `json` does (`float.__repr__`).
    """
    a = np.asarray(points)
    if a.dtype != np.float64 or a.ndim != 2 or a.shape[1] != 2 or len(a) == 0:
        return None
    out = _pairs_format(len(a)) % tuple(a.ravel().tolist())
    return None if "n" in out else out  # "nan", "inf": json writes NaN, Infinity


def moved_hull_text(o: SceneObject) -> str:
    """`hull_text(o)`, made from `hull_text_parts` and `points_text` where they apply."""
    if len(o.holes_n) == 0:
        fp = points_text(np.asarray(o.footprint_n, float))
        if fp is not None:
            head, tail = hull_text_parts(int(o.instance_id), o.name, int(o.semantic), float(o.z_top),
                                         float(o.z_bottom), bool(o.static))  # fmt: skip
            return head + fp + tail
    return hull_text(o)


class FrameText:
    """`codec.frame_json_text(f)` for the frames of one run, the text of repeated hull objects kept.

    Args:
        keep: most hull texts kept (the oldest half is dropped beyond).
    """

    def __init__(self, keep: int = 256) -> None:
        self.keep = int(keep)
        self._hulls: dict[int, tuple[SceneObject, str]] = {}

    def _hull(self, o: SceneObject) -> str:
        hit = self._hulls.get(id(o))
        if hit is not None and hit[0] is o:
            return hit[1]
        if len(self._hulls) >= self.keep:
            for k in list(self._hulls)[: self.keep // 2]:
                del self._hulls[k]
        text = moved_hull_text(o)
        self._hulls[id(o)] = (o, text)  # the object is held, so its id is not reused while kept
        return text

    def __call__(self, f: FrameInputs) -> str:
        """The frame's JSON text."""
        head = json.dumps({
            "time_s": f.time_s,
            "ego_name": f.ego_name,
            "ego_eta_n": _list(f.ego_eta_n),
            "ego_nu_b": _list(f.ego_nu_b),
            "commands": [list(c) for c in f.commands],
            "waypoints_n": _list(f.waypoints_n),
            "plan_n": _list(f.plan_n),
            "collided": f.collided,
            "notes": dict(f.notes),
        })  # fmt: skip
        return head[:-1] + ', "hulls": [' + ", ".join([self._hull(h) for h in f.hulls]) + "]}"
