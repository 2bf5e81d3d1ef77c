"""`RuleMonitor`: live COLREG values per time step and a per-episode report (one monitor per episode).

Use:
    mon = RuleMonitor(ColregParams())                 # or with channel_centreline= for Rule 9
    info["colreg"] = mon.update(t_s, own, targets)    # every step: {target name: live values}
    report = mon.report()                              # at the end: JSON-serialisable dict

`own` and the targets are `ShipTrack`s (world NED, SI). Targets come as a mapping {name: ShipTrack} or a
sequence (named "0", "1", ...); give them in a stable order or by name, since each name keeps its history.

Encounter life cycle (per target): it starts when `classify` first gives a role (range <= r_colregs_2,
TCPA > 0, predicted CPA < r_risk, all scaled to the pair's longer ship); the role is fixed then and kept
until the encounter ends: the CPA has passed (TCPA <= 0) and the range exceeds r_pref, or the range
exceeds r_colregs_2. Own course and speed changes are recorded from the start up to the first step with
TCPA <= 0 (a return to the planned course after the passing is not the manoeuvre scored). A target may have
several encounters in an episode; its rule scores are the worst over them.

Live values per target (`update`): range_m, bearing_rad (true, [0, 2 pi)), relative_bearing_rad (from own
bow, [0, 2 pi)), cpa_m, tcpa_s, encounter (the `Encounter` name of the encounter in progress, "SAFE"
outside one) and scores (the rule scores of the encounter in progress as if it ended now, else {}).

Report (`report`): per target (under "targets"): encounter (the role of its first encounter, "SAFE" if
none), encounters (each: encounter, t_start_s, t_end_s or None, r_start_m, r_cpa_m, r_manoeuvre_m,
safety_score, rule_scores), rule_scores, min_range_m, min_cpa_m (= min_range_m: the realised closest
approach), min_predicted_cpa_m (smallest predicted CPA ahead, TCPA > 0), near_miss (r_col <= min range <
r_nm), collision (min range < r_col). Overall: rule_scores (per rule, the mean over the targets it was
scored for, plus rule_9 with a channel), mean_rule_score (their mean, 1.0 when no rule applied),
min_cpa_m / min_range_m (None without targets), near_miss, collision, n_encounters, duration_s.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from asvsim.colreg._checks import finite_array, finite_float
from asvsim.colreg.classify import Encounter, sector_of
from asvsim.colreg.geometry import pair_cpa_tcpa, wrap_2pi_one
from asvsim.colreg.params import ColregParams
from asvsim.colreg.scores import EncounterSummary, channel_offset_m, encounter_scores, safety_score
from asvsim.colreg.track import ShipTrack, relative_velocity


def _wrap(angle: float) -> float:
    """A scalar angle wrapped to (-pi, pi], rad."""
    a = math.remainder(angle, 2.0 * math.pi)
    return math.pi if a == -math.pi else a


@dataclass
class _Active:
    """One encounter in progress (internal, mutable)."""

    encounter: Encounter
    params: ColregParams
    t_start_s: float
    r_start_m: float
    chi0: float
    u0: float
    r_cpa_m: float
    alpha_cpa: float
    beta_cpa: float
    r_manoeuvre_m: float | None = None
    passed: bool = False
    stbd: float = 0.0
    port: float = 0.0
    up: float = 0.0
    down: float = 0.0
    early: float = 0.0
    up_early: float = 0.0
    down_early: float = 0.0
    t_end_s: float | None = None

    def summary(self) -> EncounterSummary:
        return EncounterSummary(
            encounter=self.encounter, r_start_m=self.r_start_m, r_cpa_m=self.r_cpa_m,
            alpha_cpa_rad=self.alpha_cpa, beta_cpa_rad=self.beta_cpa, r_manoeuvre_m=self.r_manoeuvre_m,
            speed_start_mps=self.u0, course_stbd_rad=self.stbd, course_port_rad=self.port,
            speed_up_mps=self.up, speed_down_mps=self.down, course_early_rad=self.early,
            speed_up_early_mps=self.up_early, speed_down_early_mps=self.down_early)

    def record(self) -> dict[str, Any]:
        s = self.summary()
        return {"encounter": self.encounter.name, "t_start_s": self.t_start_s, "t_end_s": self.t_end_s,
                "r_start_m": self.r_start_m, "r_cpa_m": self.r_cpa_m, "r_manoeuvre_m": self.r_manoeuvre_m,
                "safety_score": float(safety_score(self.r_cpa_m, self.params)),
                "rule_scores": encounter_scores(s, self.params)}


@dataclass
class _Target:
    """History of one target (internal)."""

    params: ColregParams
    min_range_m: float = math.inf
    min_predicted_cpa_m: float = math.inf
    active: _Active | None = None
    done: list[_Active] = field(default_factory=list)


class RuleMonitor:
    """Stateful COLREG monitor of one own ship over one episode (see the module docstring).

    Args:
        params: base parameters (scaled per pair with `ColregParams.for_pair`).
        channel_centreline: (K, 2) polyline [x_n, y_n] (m, world NED) of a narrow channel's centre line;
            with it Rule 9 is scored (keep to the starboard side of it).
        channel_half_width_m: only positions within this distance of the centre line count for Rule 9 (m);
            None: every position counts.
        live_scores: put the scores of the encounter in progress into the live values of `update` (False:
            `scores` stays {}, which makes `update` about a third cheaper; the report is the same).
    """

    def __init__(self, params: ColregParams | None = None, *, channel_centreline: ArrayLike | None = None,
                 channel_half_width_m: float | None = None, live_scores: bool = True) -> None:
        self.params = params if params is not None else ColregParams()
        if not isinstance(self.params, ColregParams):
            raise ValueError(f"params must be a ColregParams, got {type(self.params).__name__}")
        self._centreline = None
        if channel_centreline is not None:
            self._centreline = finite_array(channel_centreline, "channel_centreline", 2)
            channel_offset_m([0.0, 0.0], 0.0, self._centreline)  # validates the polyline
        self._half_width = (None if channel_half_width_m is None
                            else finite_float(channel_half_width_m, "channel_half_width_m", positive=True))
        self._live_scores = bool(live_scores)
        self._targets: dict[str, _Target] = {}
        self._t_first: float | None = None
        self._t_last: float | None = None
        self._rule9_in = 0
        self._rule9_stbd = 0

    def update(self, t_s: float, own: ShipTrack,
               targets: Mapping[str, ShipTrack] | Sequence[ShipTrack]) -> dict[str, dict[str, Any]]:
        """Advance to time `t_s` (s, increasing) with own and target states; return the live values per target."""
        t = finite_float(t_s, "t_s")
        if self._t_last is not None and t <= self._t_last:
            raise ValueError(f"t_s must increase, got {t} after {self._t_last}")
        if not isinstance(own, ShipTrack):
            raise ValueError(f"own must be a ShipTrack, got {type(own).__name__}")
        named = dict(targets) if isinstance(targets, Mapping) else {str(i): tr for i, tr in enumerate(targets)}
        for name, tr in named.items():
            if not isinstance(tr, ShipTrack):
                raise ValueError(f"targets[{name!r}] must be a ShipTrack, got {type(tr).__name__}")
        self._t_first = t if self._t_first is None else self._t_first
        self._t_last = t
        self._update_rule9(own)
        if not named:
            return {}
        live: dict[str, dict[str, Any]] = {}
        for name, tr in named.items():  # scalar arithmetic: 1-3 targets, every step
            tgt = self._targets.get(name)
            if tgt is None:
                tgt = self._targets[name] = _Target(params=self.params.for_pair(own.length_m, tr.length_m))
            dx, dy = tr.x_n - own.x_n, tr.y_n - own.y_n
            rng = math.hypot(dx, dy)
            bearing = wrap_2pi_one(math.atan2(dy, dx))
            beta = wrap_2pi_one(bearing - own.psi)
            alpha = wrap_2pi_one(bearing + math.pi - tr.psi)
            cpa, tcpa = pair_cpa_tcpa(dx, dy, *relative_velocity(own, tr))
            code = sector_of(beta, alpha, self.params)
            live[name] = self._step_target(tgt, t, own, rng, alpha, beta, cpa, tcpa, code)
            live[name].update(bearing_rad=bearing, relative_bearing_rad=beta)
        return live

    def _step_target(self, tgt: _Target, t: float, own: ShipTrack, rng: float, alpha: float, beta: float,
                     cpa: float, tcpa: float, code: Encounter) -> dict[str, Any]:
        p = tgt.params
        tgt.min_range_m = min(tgt.min_range_m, rng)
        if tcpa > 0.0:
            tgt.min_predicted_cpa_m = min(tgt.min_predicted_cpa_m, cpa)
        act = tgt.active
        if act is None and rng <= p.r_colregs_2_m and tcpa > 0.0 and cpa < p.r_risk_m and code != Encounter.SAFE:
            act = tgt.active = _Active(encounter=code, params=p, t_start_s=t, r_start_m=rng, chi0=own.cog,
                                       u0=own.sog, r_cpa_m=rng, alpha_cpa=_wrap(alpha),
                                       beta_cpa=_wrap(beta))
        live: dict[str, Any] = {"range_m": rng, "cpa_m": cpa, "tcpa_s": tcpa, "encounter": "SAFE", "scores": {}}
        if act is None:
            return live
        if rng < act.r_cpa_m:
            act.r_cpa_m, act.alpha_cpa, act.beta_cpa = rng, _wrap(alpha), _wrap(beta)
        if tcpa <= 0.0:
            act.passed = True
        if not act.passed:
            self._record_manoeuvre(act, own, rng)
        live["encounter"] = act.encounter.name
        if self._live_scores:
            live["scores"] = encounter_scores(act.summary(), p)
        if (act.passed and rng > p.r_pref_m) or rng > p.r_colregs_2_m:
            act.t_end_s = t
            tgt.done.append(act)
            tgt.active = None
        return live

    @staticmethod
    def _record_manoeuvre(act: _Active, own: ShipTrack, rng: float) -> None:
        p = act.params
        dchi = _wrap(own.cog - act.chi0)
        du = own.sog - act.u0
        act.stbd, act.port = max(act.stbd, dchi), max(act.port, -dchi)
        act.up, act.down = max(act.up, du), max(act.down, -du)
        if rng > p.r_colregs_4_m:
            act.early = max(act.early, abs(dchi))
            act.up_early, act.down_early = max(act.up_early, du), max(act.down_early, -du)
        # a speed change counts from delta_speed_md of the start speed (of the apparent change when stopped)
        du_md = p.delta_speed_md * (act.u0 if act.u0 > 0.0 else p.delta_speed_app_mps)
        if act.r_manoeuvre_m is None and (abs(dchi) >= p.delta_course_md_rad or abs(du) >= du_md):
            act.r_manoeuvre_m = rng

    def _update_rule9(self, own: ShipTrack) -> None:
        if self._centreline is None:
            return
        off = float(channel_offset_m(own.position, own.cog, self._centreline))
        if self._half_width is not None and abs(off) > self._half_width:
            return
        self._rule9_in += 1
        self._rule9_stbd += off >= 0.0

    def report(self) -> dict[str, Any]:
        """The per-episode report (JSON-serialisable; see the module docstring). Does not change the monitor."""
        per_target: dict[str, dict[str, Any]] = {}
        per_rule: dict[str, list[float]] = {}
        n_enc = 0
        for name, tgt in self._targets.items():
            encs = [*tgt.done, *([tgt.active] if tgt.active is not None else [])]
            records = [e.record() for e in encs]
            n_enc += len(records)
            scores: dict[str, float] = {}
            for rec in records:
                for rule, value in rec["rule_scores"].items():
                    scores[rule] = min(value, scores.get(rule, 1.0))
            for rule, value in scores.items():
                per_rule.setdefault(rule, []).append(value)
            p = tgt.params
            per_target[name] = {
                "encounter": records[0]["encounter"] if records else "SAFE",
                "encounters": records,
                "rule_scores": scores,
                "min_range_m": tgt.min_range_m,
                "min_cpa_m": tgt.min_range_m,
                "min_predicted_cpa_m": None if math.isinf(tgt.min_predicted_cpa_m) else tgt.min_predicted_cpa_m,
                "near_miss": bool(p.r_col_m <= tgt.min_range_m < p.r_nm_m),
                "collision": bool(tgt.min_range_m < p.r_col_m),
            }
        rule_scores = {rule: float(np.mean(v)) for rule, v in sorted(per_rule.items(), key=lambda kv: int(kv[0][5:]))}
        if self._centreline is not None:
            rule_scores["rule_9"] = self._rule9_stbd / self._rule9_in if self._rule9_in else 1.0
        min_range = min((t["min_range_m"] for t in per_target.values()), default=None)
        return {
            "targets": per_target,
            "rule_scores": rule_scores,
            "mean_rule_score": float(np.mean(list(rule_scores.values()))) if rule_scores else 1.0,
            "min_cpa_m": min_range,
            "min_range_m": min_range,
            "near_miss": any(t["near_miss"] for t in per_target.values()),
            "collision": any(t["collision"] for t in per_target.values()),
            "n_encounters": n_enc,
            "duration_s": 0.0 if self._t_first is None or self._t_last is None else self._t_last - self._t_first,
        }
