"""Lane-change maneuver decision of thesis chapter 3: events E1-E15, states S1-S8.

Inputs (Table 3.4, 3.5): vehicle a (slower, ahead in the ego lane, gap e_i), the set
speed v_des, the ego's speed v_E, and per adjacent lane the nearest vehicle ahead and
behind (candidates for vehicle b).  Output (Table 3.3): the state, v_Ef, d and T,
and the TTC/TIV figures the driver can act on.

The decision for one side, with b the nearer candidate ("primary"):

1. E15 (e_i < d_max, a slower than v_des) gates the module; otherwise S8_CRUISE.
2. Speed class of b (section 3.3.2-3.3.3), total over all orderings:
   v_b <= v_a: "slow" (E9/E10) | v_a < v_b <= max(v_E, v_a): "between" (E11-E13) |
   max(v_E, v_a) < v_b <= v_des: "faster" (E5-E8) | v_b > v_des: "fastest" (E1-E4).
3. Position: ahead (x_b > x_E + (l_E + l_b)/2), alongside, behind.
4. The event of that class and position, with the start indicators TTC > 1 s and
   TIV > 0.5 s required for every change (D23), gives the state and v_Ef (Table 3.1).
5. T = T*(v_Ef) from lc_planner (section 4.1.2).  d starts from its nominal value and
   is clamped into the window where the end gaps to every candidate keep TTC and TIV
   (the inequalities 3.3.3, 3.3.6-3.3.8, generalised to both neighbours, with a margin).
6. The planner must find an admissible a6 for the primary b (section 4.2); if not, WAIT.

No state is reached twice for one input, every input reaches one (tests: totality).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace


from lc_common import rules
from lc_common.contract import ABORT_EVENT, ManeuverState
from lc_common.road import RoadParams, lane_centre, lane_index
from lc_common.vehicle import VehicleParams
from lc_common.params import param
from lc_planner import optimal
from lc_planner.obstacle import Obstacle, PlannerError, Request, plan

from . import regulation
from .indicators import tiv_s, ttc_s


State = ManeuverState   # Table 3.1's states, as the contract carries them on /maneuver/state


PROFILES = ("thesis", "regulation")

CHANGE_STATES = {State.S1_NORMAL_LC, State.S3_ACCEL_LEAD_B, State.S4_ACCEL_FOLLOW_B, State.S5_ACCEL_LEAD_B_VDES,
                 State.S6_DECEL_FOLLOW_B, State.S7_ACCEL_LEAD_B_DSTAR}


@dataclass(frozen=True)
class ManeuverParams:
    ttc_min_s: float = param(1.0, "s", 0.1, 10.0, "TTC threshold of section 3.2")
    tiv_min_s: float = param(0.5, "s", 0.1, 5.0, "TIV threshold of section 3.2")
    v_t_mps: float = param(3.0, "m/s", 0.0, 20.0, "v_T of E3: how far above v_des the ego may go to lead b")
    d_max_time_s: float = param(3.0, "s", 0.5, 10.0, "d_max = T v_E of E15 (the ACC's T)")
    margin_m: float = param(2.0, "m", 0.0, 50.0, "margin on the d window of the end-gap inequalities")
    a_lat_max_mps2: float = param(1.962, "m/s^2", 0.2, 10.0, "A_max of the optimal T* (eq. 4.1.34), 0.2 g")
    a_acc_mps2: float = param(2.94, "m/s^2", 0.1, 10.0, "longitudinal acceleration bound of the plan check")
    a_dec_mps2: float = param(-2.94, "m/s^2", -10.0, -0.1, "longitudinal deceleration bound of the plan check")
    allow_right: bool = param(True, doc="consider changes to the right (passing on the left is preferred)")
    check_plan: bool = param(True, doc="a change is advised only if lc_planner finds an admissible a6")
    prediction: str = param("tracked", choices=("tracked", "constant_speed"),
                            doc="the neighbours' motion over the change in the d window and the plan check: the "
                                "tracker's (constant acceleration where observed, its covariance) or section "
                                "3.3's constant speed (the thesis, for comparison)")
    sigma_k: float = param(1.0, "", 0.0, 5.0, "tracked: the end gaps keep this many predicted standard "
                           "deviations of the neighbour's position, sqrt(var_x + var_vx T^2)")
    a_pred_max_mps2: float = param(4.0, "m/s^2", 0.0, 10.0, "tracked: |acceleration| predicted at most this")
    abort_tiv_s: float = param(1.0, "s", 0.1, 5.0, "during a change, a vehicle that entered the target lane "
                               "within this time gap (or TTC <= ttc_min) is a reason to go back (D41)")
    entry_margin_m: float = param(2.0, "m", 0.0, 20.0, "regulation: a change is first advised only with this much "
                                  "more than R79's S_rear, R171's and RSS's distances need; while it is advised it "
                                  "holds without it (D53: the advice does not flicker at the limit)")
    driver_lc_min_s: float = param(2.5, "s", 1.0, 20.0, "regulation: the shortest lateral move the driver may steer, "
                                   "whatever T is advised (the checks cover it, D52; the sweeps' drivers take "
                                   "2.5-7.5 s)")
    driver_lc_max_s: float = param(7.5, "s", 1.0, 30.0, "regulation: the longest")
    profile: str = param("thesis", choices=PROFILES,
                         doc="thesis: section 3.2's TTC and TIV alone; regulation: also UN R79's S_rear and R171's "
                             "3 m/s^2 for the target lane's rear vehicle at the predicted marking crossing, and "
                             "R171's lateral bounds on the plan (docs/regulation.md)")

    def check(self) -> None:
        if self.driver_lc_min_s > self.driver_lc_max_s:
            raise ValueError(f"driver_lc_min_s: {self.driver_lc_min_s} s is above driver_lc_max_s "
                             f"{self.driver_lc_max_s} s")
        if self.profile == "regulation":
            if self.a_lat_max_mps2 > rules.R171_LAT_ACCEL_MPS2 + 1e-12:
                raise ValueError(f"a_lat_max_mps2: the regulation profile plans at most R171's "
                                 f"{rules.R171_LAT_ACCEL_MPS2} m/s^2 of lateral acceleration")
            if self.a_dec_mps2 < -rules.R171_DECEL_MPS2 - 1e-12:
                raise ValueError(f"a_dec_mps2: the regulation profile plans at most R171's "
                                 f"{rules.R171_DECEL_MPS2} m/s^2 of deceleration during a change")


@dataclass(frozen=True)
class Car:
    x_m: float          # centre, map frame
    v_mps: float
    length_m: float = 4.8
    width_m: float = 1.8
    y_m: float = 0.0
    id: int = -1
    a_mps2: float = 0.0      # the tracker's estimate (constant-acceleration model), and its variances:
    var_x: float = 0.0       # position [m^2] ...
    var_vx: float = 0.0      # ... and speed [m^2/s^2]


@dataclass(frozen=True)
class Situation:
    x_m: float
    y_m: float
    v_mps: float
    v_des_mps: float
    a: Car | None
    # per side (+1 left, -1 right): (nearest ahead, nearest behind) in that lane
    left: tuple = (None, None)
    right: tuple = (None, None)
    a_mps2: float = 0.0       # the ego's acceleration, from its odometry over the last 0.25 s (the regulation's R171)


@dataclass(frozen=True)
class Decision:
    state: State
    event: str
    side: int = 0
    v_ef: float | None = None
    d: float | None = None
    T: float | None = None
    b: Car | None = None
    reason: str = ""
    ttc_front: float = math.inf
    ttc_rear: float = math.inf
    tiv_front: float = math.inf
    tiv_rear: float = math.inf
    wait_s: float | None = None
    end: dict = field(default_factory=dict)

    @property
    def advised(self) -> bool:
        return self.state in CHANGE_STATES


def speed_class(v_e: float, v_a: float, v_b: float, v_des: float) -> str:
    """The four velocity cases of section 3.3.2-3.3.3, made total (boundaries included once)."""
    if v_b <= v_a:
        return "slow"          # E9, E10
    if v_b <= max(v_e, v_a):
        return "between"       # E11-E13
    if v_b <= v_des:
        return "faster"        # E5-E8
    return "fastest"           # E1-E4


def position(x_e: float, l_e: float, b: Car) -> tuple[str, float]:
    """("ahead" | "alongside" | "behind", bumper gap >= 0)."""
    rel, half = b.x_m - x_e, 0.5 * (l_e + b.length_m)
    if rel > half:
        return "ahead", rel - half
    if rel < -half:
        return "behind", -rel - half
    return "alongside", 0.0


# event of (class, position) when the start indicators hold, and its state; "wait" events otherwise
EVENT_TABLE = {
    ("fastest", "ahead"): ("E1", State.S1_NORMAL_LC), ("fastest", "alongside"): ("E2", State.S2_WAIT),
    ("fastest", "behind"): ("E3", State.S3_ACCEL_LEAD_B),
    ("faster", "ahead"): ("E5", State.S4_ACCEL_FOLLOW_B), ("faster", "alongside"): ("E6", State.S2_WAIT),
    ("faster", "behind"): ("E7", State.S5_ACCEL_LEAD_B_VDES),
    ("slow", "ahead"): ("E9", State.S2_WAIT), ("slow", "alongside"): ("E9", State.S2_WAIT),
    ("slow", "behind"): ("E10", State.S1_NORMAL_LC),
    ("between", "ahead"): ("E11", State.S6_DECEL_FOLLOW_B), ("between", "alongside"): ("E12", State.S2_WAIT),
    ("between", "behind"): ("E13", State.S7_ACCEL_LEAD_B_DSTAR),
}
OTHERWISE = {"fastest": "E4", "faster": "E8", "slow": "E9", "between": "E12"}
T_STRETCH = (1.0, 1.3, 1.6, 2.0)  # lane-change durations tried, in units of T*


class ManeuverCore:
    def __init__(self, p: ManeuverParams, road: RoadParams = RoadParams(), vehicle: VehicleParams = VehicleParams()):
        self.p, self.road, self.vehicle = p, road, vehicle

    # -- one side ----------------------------------------------------------------------
    def _start_ok(self, s: Situation, b: Car) -> tuple[bool, dict]:
        pos, gap = position(s.x_m, self.vehicle.length_m, b)
        if pos == "alongside":
            return False, {"ttc": 0.0, "tiv": 0.0, "pos": pos}
        if pos == "ahead":
            ttc, tiv = ttc_s(gap, s.v_mps, b.v_mps), tiv_s(gap, s.v_mps)
        else:
            ttc, tiv = ttc_s(gap, b.v_mps, s.v_mps), tiv_s(gap, b.v_mps)
        return ttc > self.p.ttc_min_s and tiv > self.p.tiv_min_s, {"ttc": ttc, "tiv": tiv, "pos": pos, "gap": gap}

    def predict(self, b: Car, T: float) -> tuple[float, float, float]:
        """b over the change of duration T: (distance travelled, speed at T, standard deviation of its position
        at T).  ``constant_speed``: (v T, v, 0), section 3.3.  ``tracked``: the tracker's constant acceleration
        (bounded by a_pred_max), stopping at standstill, and sqrt(var_x + var_vx T^2) (its covariance, the
        linear growth lc_planner predicts b with, section 4.2)."""
        if self.p.prediction == "constant_speed":
            return b.v_mps * T, b.v_mps, 0.0
        a = min(max(b.a_mps2 if math.isfinite(b.a_mps2) else 0.0, -self.p.a_pred_max_mps2), self.p.a_pred_max_mps2)
        t = T if a >= 0 or b.v_mps + a * T >= 0 else b.v_mps / -a
        sigma = math.sqrt(max(b.var_x, 0.0) + max(b.var_vx, 0.0) * T * T)
        return b.v_mps * t + 0.5 * a * t * t, b.v_mps + a * t, sigma

    def _window(self, s: Situation, cands: list[Car], v_ef: float, T: float) -> tuple[float, float]:
        """d keeping TTC > ttc_min and TIV > tiv_min at the end to every candidate (eq. 3.3.3-3.3.8), b's motion
        as ``predict`` says (constant speed: exactly the thesis's v_b T; tracked: the worse of that and its
        predicted motion, and the pessimistic side of its position by sigma_k standard deviations)."""
        p, lo, hi = self.p, -math.inf, math.inf
        for b in cands:
            pos, gap = position(s.x_m, self.vehicle.length_m, b)
            moved, v_b, sigma = self.predict(b, T)
            # never more optimistic than section 3.3: a braking follower or an accelerating leader may stop doing
            # so (a SUMO driver reacting for a moment), so the worse of the two motions counts
            worse = max if pos == "behind" else min
            moved, v_b = worse(moved, b.v_mps * T), worse(v_b, b.v_mps)
            if pos == "behind":   # end gap = d + d_i - v_b T   (eq. 3.3.2)
                need = max(p.tiv_min_s * v_b, p.ttc_min_s * max(v_b - v_ef, 0.0))
                lo = max(lo, moved + p.sigma_k * sigma - gap + need + p.margin_m)
            else:                 # end gap = d_i + v_b T - d   (eq. 3.3.5)
                need = max(p.tiv_min_s * v_ef, p.ttc_min_s * max(v_ef - v_b, 0.0))
                hi = min(hi, gap + moved - p.sigma_k * sigma - need - p.margin_m)
        return lo, hi

    def _wait_s(self, s: Situation, b: Car, pos: str) -> float | None:
        """Rough time until the change opens, at constant speeds."""
        p = self.p
        half = 0.5 * (self.vehicle.length_m + b.length_m)
        rel = b.x_m - s.x_m
        if b.v_mps > s.v_mps + 0.1:      # b passes us: wait until it is ahead with a safe TIV
            return max(0.0, (half + p.tiv_min_s * s.v_mps - rel) / (b.v_mps - s.v_mps))
        if b.v_mps < s.v_mps - 0.1:      # we pass b: wait until it is behind with a safe TIV
            return max(0.0, (rel + half + p.tiv_min_s * b.v_mps) / (s.v_mps - b.v_mps))
        return None

    def decide_side(self, s: Situation, side: int, held: bool = False) -> Decision | None:
        """The decision for one side; ``held``: a change to it is advised now (D53: no entry margin)."""
        p = self.p
        lane = lane_index(s.y_m, self.road.lane_width_m, self.road.lanes)
        if not 0 <= lane + side < self.road.lanes or (side < 0 and not p.allow_right):
            return None
        ahead, behind = s.left if side > 0 else s.right
        cands = [c for c in (ahead, behind) if c is not None]
        # without vehicle a (a side checked because the driver signals) nothing is slower than b
        v_e, v_a, v_des = s.v_mps, (s.a.v_mps if s.a is not None else 0.0), s.v_des_mps
        if not cands:
            event, state, primary = "free", State.S1_NORMAL_LC, None
        else:
            primary = min(cands, key=lambda c: position(s.x_m, self.vehicle.length_m, c)[1])
            cls = speed_class(v_e, v_a, primary.v_mps, v_des)
            pos, _ = position(s.x_m, self.vehicle.length_m, primary)
            event, state = EVENT_TABLE[(cls, pos)]
            # E3 also bounds how far above the set speed leading b takes the ego (D24)
            if event == "E3" and primary.v_mps - v_des >= p.v_t_mps:
                event, state = "E4", State.S2_WAIT
            if state is not State.S2_WAIT:
                for c in cands:
                    ok, _ = self._start_ok(s, c)
                    if not ok:
                        event, state = OTHERWISE[cls], State.S2_WAIT
                        break
        ind = self._indicators(s, ahead, behind)
        if state is State.S2_WAIT:
            pos = position(s.x_m, self.vehicle.length_m, primary)[0]
            return Decision(State.S2_WAIT, event, side, b=primary, reason=f"{event}: vehicle b {pos}",
                            wait_s=self._wait_s(s, primary, pos), **ind)
        v_ef = {State.S1_NORMAL_LC: v_e, State.S3_ACCEL_LEAD_B: primary.v_mps if primary else v_e,
                State.S4_ACCEL_FOLLOW_B: primary.v_mps if primary else v_e, State.S5_ACCEL_LEAD_B_VDES: v_des,
                State.S6_DECEL_FOLLOW_B: primary.v_mps if primary else v_e,
                State.S7_ACCEL_LEAD_B_DSTAR: v_des}[state]
        v_ef = max(v_ef, 0.5)
        # T*(v_Ef) first (section 3.3: "calculate T using the approximated optimized
        # solution"), then longer changes if the window or the plan fails (D26)
        T0, d_star = optimal.optimal(max(v_ef, 1.0), self.road.lane_width_m, p.a_lat_max_mps2)
        if state in (State.S1_NORMAL_LC, State.S7_ACCEL_LEAD_B_DSTAR):
            T0, d_star = optimal.optimal(max(v_e, 1.0), self.road.lane_width_m, p.a_lat_max_mps2)
        why = ""
        for stretch in T_STRETCH:
            T = T0 * stretch
            if state is State.S1_NORMAL_LC:
                nominal = d_star + v_e * (T - T0)
            elif state is State.S7_ACCEL_LEAD_B_DSTAR:
                nominal = max(d_star + v_e * (T - T0), 0.5 * (v_e + v_ef) * T)
            else:
                nominal = 0.5 * (v_e + v_ef) * T
            lo, hi = self._window(s, cands, v_ef, T)
            if lo > hi:
                why = f"gap too short (d must be in [{lo:.1f}, {hi:.1f}] m)"
                continue
            dec = Decision(state, event, side, v_ef, min(max(nominal, lo), hi), T, primary, **ind)
            why, a6 = self._plan_check(s, dec, side) if p.check_plan else ("", None)
            if not why and p.profile == "regulation":
                why = regulation.check(self, s, dec, side, cands, a6, 0.0 if held else p.entry_margin_m)
            if not why:
                return replace(dec, end=self.end_indicators(s, dec, cands))
        return Decision(State.S2_WAIT, event, side, b=primary, reason=f"{event}: {why}", **ind)

    def _request(self, s: Situation, dec: Decision, side: int) -> Request:
        p, w = self.p, self.road.lane_width_m
        lane = lane_index(s.y_m, w, self.road.lanes)
        return Request(s.v_mps, dec.v_ef, dec.T, dec.d, side * w, y0_m=lane_centre(lane, w),
                       length_m=self.vehicle.length_m, width_m=self.vehicle.width_m, a_acc_mps2=p.a_acc_mps2,
                       a_dec_mps2=p.a_dec_mps2, n_samples=101)

    def _plan_check(self, s: Situation, dec: Decision, side: int) -> tuple[str, float | None]:
        """Why lc_planner would find no admissible a6 for the primary b ("" if it does), and the a6."""
        p = self.p
        lane = lane_index(s.y_m, self.road.lane_width_m, self.road.lanes)
        w = self.road.lane_width_m
        req = self._request(s, dec, side)
        obs = None
        if dec.b is not None:
            b = dec.b
            if p.prediction == "tracked":     # b as lc_planner will predict it (lc_planner.session)
                obs = Obstacle.tracked(b.x_m - s.x_m, b.v_mps, lane_centre(lane + side, w), b.a_mps2, b.length_m,
                                       b.width_m, b.var_x, b.var_vx)
            else:
                obs = Obstacle(b.x_m - s.x_m, b.v_mps, lane_centre(lane + side, w), 0.0, b.length_m, b.width_m)
        try:
            pl = plan(req, obs)
        except PlannerError as exc:
            return f"no plan: {exc}", None
        return ("", pl.a6) if pl.a6 is not None else (f"no plan: {pl.reason}", None)

    def abort_check(self, s: Situation, side: int, planned_ids: frozenset) -> Decision | None:
        """During a change, while the ego's centre is still in its lane (the roles of ``s`` are by that lane):
        should the driver go back?  Yes (D41) when a vehicle that was not in the target lane when the change
        began (its id is not in ``planned_ids``) breaks the start indicators there (TTC > ttc_min and TIV >
        tiv_min, D23; alongside breaks them) or is within ``abort_tiv_s`` (1 s), or a vehicle the change was
        planned with closes to TTC <= ttc_min (its TIV may dip below tiv_min on the way: the plan's end gaps
        were checked).  Current speeds (section
        3.3), the tracks' estimates."""
        ahead, behind = s.left if side > 0 else s.right
        for c in (ahead, behind):
            if c is None:
                continue
            ok, ind = self._start_ok(s, c)
            new = c.id not in planned_ids
            close = ind["pos"] == "alongside" or ind["tiv"] < self.p.abort_tiv_s
            bad = (not ok or close) if new else (ind["pos"] != "alongside" and ind["ttc"] <= self.p.ttc_min_s)
            how = "entered the target lane" if new else "closes in the target lane"
            if (not bad and self.p.profile == "regulation" and ind["pos"] == "behind" and c.v_mps >= s.v_mps
                    and ind["gap"] < rules.s_rear_m(c.v_mps, s.v_mps)):
                bad, how = True, f"is within R79's S_rear {rules.s_rear_m(c.v_mps, s.v_mps):.1f} m"
            if bad:
                return Decision(State.S2_WAIT, ABORT_EVENT, side, b=c,
                                reason=f"abort: vehicle {c.id} {how} ({ind['pos']}, TTC {ind['ttc']:.2f} s, "
                                       f"TIV {ind['tiv']:.2f} s): steer back", **self._indicators(s, ahead, behind))
        return None

    def _indicators(self, s: Situation, ahead: Car | None, behind: Car | None) -> dict:
        out = {}
        if ahead is not None:
            _, gap = position(s.x_m, self.vehicle.length_m, ahead)
            out["ttc_front"], out["tiv_front"] = ttc_s(gap, s.v_mps, ahead.v_mps), tiv_s(gap, s.v_mps)
        if behind is not None:
            _, gap = position(s.x_m, self.vehicle.length_m, behind)
            out["ttc_rear"], out["tiv_rear"] = ttc_s(gap, behind.v_mps, s.v_mps), tiv_s(gap, behind.v_mps)
        return out

    def end_indicators(self, s: Situation, dec: Decision, cands: list[Car]) -> dict:
        """TTC/TIV at the end of the change for each candidate, its motion as ``predict`` says (the mean)."""
        out = {}
        for c in cands:
            pos, gap = position(s.x_m, self.vehicle.length_m, c)
            moved, v_c, _ = self.predict(c, dec.T)
            if pos == "behind":
                g = dec.d + gap - moved
                out["rear"] = (g, ttc_s(g, v_c, dec.v_ef), tiv_s(g, v_c))
            else:
                g = gap + moved - dec.d
                out["front"] = (g, ttc_s(g, dec.v_ef, v_c), tiv_s(g, dec.v_ef))
        return out

    # -- the whole machine ------------------------------------------------------------------
    def decide(self, s: Situation, held_side: int = 0) -> Decision:
        """Exactly one state for any situation (global exit first: E15 / no need -> S8); ``held_side``: the side
        a change is advised to now (D53)."""
        p = self.p
        bad = [v for v in (s.x_m, s.y_m, s.v_mps, s.v_des_mps) if not math.isfinite(v)]
        if bad or s.v_mps < 0 or s.v_des_mps < 0:
            return Decision(State.S2_WAIT, "bad_input", reason="ego state not finite or negative")
        a = s.a
        if a is None:
            return Decision(State.S8_CRUISE, "no_a", reason="no preceding vehicle a")
        if not (math.isfinite(a.x_m) and math.isfinite(a.v_mps)) or a.v_mps < 0:
            return Decision(State.S2_WAIT, "bad_input", reason="vehicle a not finite or negative")
        e_i = a.x_m - 0.5 * a.length_m - (s.x_m + 0.5 * self.vehicle.length_m)
        if not e_i < p.d_max_time_s * max(s.v_mps, 1.0):
            return Decision(State.S8_CRUISE, "not_E15", reason="vehicle a beyond d_max")
        if a.v_mps >= s.v_des_mps:
            return Decision(State.S8_CRUISE, "a_not_slower", reason="vehicle a is not slower than v_des")
        for side in (s.left, s.right):
            for c in side:
                if c is not None and (not (math.isfinite(c.x_m) and math.isfinite(c.v_mps)) or c.v_mps < 0):
                    return Decision(State.S2_WAIT, "bad_input", reason="vehicle b not finite or negative")
        options = [d for d in (self.decide_side(s, 1, held_side == 1), self.decide_side(s, -1, held_side == -1))
                   if d is not None]
        if not options:
            return Decision(State.S2_WAIT, "no_lane", reason="no adjacent lane")
        # pass on the left when it is open; the right only when the left is not (D25)
        for d in options:
            if d.advised:
                return d
        return options[0]
