"""UN R157's competent and careful (CC) human driver (Annex 4, Appendix 3), as an ego controller.

R157 uses this model to decide whether a collision in a cut-in, cut-out or deceleration scenario was
preventable: would a careful human driver have avoided it?  Here it can drive the ego instead of the system
(``ego: {controller: cc_driver}``), on the same scenario, so that a run of the system can be compared with
the careful driver's (docs/regulation.md).  The numbers are the regulation's (../shared/standards.md); the
European Commission JRC's reference implementation (``ec-jrc/JRC-FSM``, ``utility/models.py``) was read for
how they combine, not copied.

The driver keeps its lane and its speed (it does not steer or follow: R157's model is a braking response).
It perceives a vehicle ahead as a risk when both hold:
* the vehicle is in the ego's lane, or its centre is more than ``wander_m`` (0.375 m) from its own lane centre
  toward the ego's lane (a cut-in);
* the ego closes on it with a TTC below ``critical_ttc_s`` (2 s; R157's cut-in danger threshold).

From that tick, ``perception_s`` (0.4 s) of risk perception and ``reaction_s`` (0.75 s) of reaction pass with
the foot off the accelerator (no acceleration).  Then it brakes, the deceleration growing at ``jerk_mps3``
(12.65 m/s^3) up to ``decel_max_mps2`` (0.774 g).  It keeps braking while the risk lasts, and holds its speed
again once the vehicle is no longer closer in time than the threshold (the cutter is as fast, or gone).

Where JRC's code departs from the text we follow the text: braking starts 0.4 + 0.75 s after the
perception point (JRC counts one reaction time), and there is no "release deceleration" during the
reaction.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


G = 9.81


@dataclass(frozen=True)
class CcParams:
    wander_m: float = 0.375          # the lateral wandering of a vehicle in its lane (perception of a cut-in)
    perception_s: float = 0.4        # risk perception time
    reaction_s: float = 0.75         # from the end of perception to the start of braking
    jerk_mps3: float = 12.65         # the braking builds up at this rate ...
    decel_max_mps2: float = 0.774 * G   # ... to this
    critical_ttc_s: float = 2.0      # R157's cut-in danger threshold


class CcDriver:
    """One ego's careful driver: ``accel(t, ego, others)`` each step gives the acceleration it applies."""

    def __init__(self, lane_width_m: float, p: CcParams = CcParams()):
        self.w, self.p = lane_width_m, p
        self.perceived_t: float | None = None     # when the risk was first perceived
        self.decel = 0.0
        self.perceived: list[tuple[float, int]] = []   # (t, vehicle id) of every perception, for the record

    def risk(self, x_e: float, y_e: float, v_e: float, length_e: float, others) -> int | None:
        """The id of the vehicle perceived as a risk now, or None.  ``others``: (id, x, y, vx, length) rows."""
        lane_e = math.floor(y_e / self.w)
        worst, worst_ttc = None, self.p.critical_ttc_s
        for vid, x, y, vx, length in others:
            if x <= x_e:
                continue
            lane = math.floor(y / self.w)
            centre = (lane + 0.5) * self.w
            toward = (y - centre) * (1.0 if lane_e > lane else -1.0)     # > 0: off its centre toward the ego
            in_ego_lane = lane == lane_e
            if not (in_ego_lane or (abs(lane - lane_e) == 1 and toward > self.p.wander_m)):
                continue
            gap = x - x_e - 0.5 * (length + length_e)
            closing = v_e - vx
            ttc = gap / closing if closing > 1e-9 else math.inf
            if gap <= 0.0 or ttc < worst_ttc:
                worst, worst_ttc = int(vid), (0.0 if gap <= 0.0 else ttc)
        return worst

    def accel(self, t: float, dt: float, x_e: float, y_e: float, v_e: float, length_e: float, others) -> float:
        vid = self.risk(x_e, y_e, v_e, length_e, others)
        if vid is None:
            self.perceived_t, self.decel = None, 0.0       # no risk (any more): hold the speed
            return 0.0
        if self.perceived_t is None:
            self.perceived_t = t
            self.perceived.append((t, vid))
        if t < self.perceived_t + self.p.perception_s + self.p.reaction_s - 1e-9:
            return 0.0                                       # perceiving, then reacting: off the accelerator
        self.decel = min(self.decel + self.p.jerk_mps3 * dt, self.p.decel_max_mps2)
        return -self.decel if v_e > 0.0 else 0.0


def stopping_distance_m(v: float, p: CcParams = CcParams()) -> float:
    """How far the careful driver travels from perceiving a risk until it stands, at speed ``v`` (closed form:
    the perception and reaction at v, the jerk-limited build-up, then the full deceleration)."""
    t_r = p.perception_s + p.reaction_s
    t_j = p.decel_max_mps2 / p.jerk_mps3
    dv_j = 0.5 * p.jerk_mps3 * t_j * t_j
    if dv_j >= v:                       # it stands before the braking is fully built up
        t = (2.0 * v / p.jerk_mps3) ** 0.5
        return v * t_r + v * t - p.jerk_mps3 * t ** 3 / 6.0
    d_j = v * t_j - p.jerk_mps3 * t_j ** 3 / 6.0
    v1 = v - dv_j
    return v * t_r + d_j + v1 * v1 / (2.0 * p.decel_max_mps2)
