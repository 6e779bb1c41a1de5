"""Driver model: holds the set speed, keeps the lane, and changes lane when scripted
or when the system advises it, steering a doublet like Fig. 2.7 of the thesis.

A human steers a lane change closed loop: we model it as tracking the minimum-jerk
lateral path y_ref(tau) = y0 + dy * q(g * tau / T_lc), q(s) = 10 s^3 - 15 s^4 + 6 s^5,
with the feed-forward steering that produces y_ref'' (a smooth doublet, the shape of
Fig. 2.7) plus a critically damped correction.  For the heading rate
psi' = (r/delta) * delta (kinematic r/delta = v/L, understeering bicycle v/(L + K v^2))
and y'' ~ v psi', the feed-forward is delta_ff = y_ref'' / (v * r/delta).
The steer gain g is the driver's pace against the nominal duration T_lc:
g > 1 over-steers (the lateral motion runs ahead, the doublet is g^2 larger),
g < 1 under-steers.  T_lc is ``duration_s``, or with ``duration_from_advice`` the
advised T of the change (the planner's quintic is this same minimum-jerk profile, so
a driver with g = 1 steers exactly the planned lateral motion, ``signal_s`` late).
The indicator goes on ``signal_s`` before steering and off once the car is settled
in the target lane (``signal: always``); ``never`` steers without it, ``late`` switches it on
``signal_late_s`` after the steering starts (issue 31).  ``wander_m``: lane keeping drifts slowly
off the lane centre, by up to that much (three sinusoids of 17, 29 and 43 s, seeded phases).  With ``abort_at_progress`` the driver gives up when that share of
the lateral distance is covered: indicator off, a minimum-jerk path back to the
original lane's centre from where they are, and no second attempt.  The same happens, with
``abort_on_advice`` (the default), ``reaction_s`` after the system advises an abort (a
vehicle entered the target lane: lc_maneuver's ``abort``), before the car is over the line.
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from lc_common.road import lane_centre
from lc_common.vehicle import VehicleParams

from .models import yaw_rate_gain
from .scenario import DriverSpec


class Phase(enum.Enum):
    KEEP = "keep"        # lane keeping, no intention
    SIGNAL = "signal"    # indicator on, about to steer
    STEER = "steer"      # open-loop doublet of Fig. 2.7
    SETTLE = "settle"    # lane keeping on the target lane, indicator still on


@dataclass
class DriverOutput:
    steer_wheel_rad: float
    front_wheel_rad: float
    set_speed_mps: float
    left: bool
    right: bool
    gap_button: bool = False


LANE_KEEP_OMEGA = 0.8       # rad/s, natural frequency of the lane-keeping loop
MAX_FRONT_WHEEL_RAD = 0.5   # a driver's hands cannot steer further (about 460 deg at the wheel)
SETTLED_Y_M = 0.15          # indicator off within this of the target centre ...
SETTLED_VY_MPS = 0.1        # ... and this lateral speed
WANDER_PERIODS_S = (17.0, 29.0, 43.0)   # the lane-keeping wander's periods (slow: a driver's drift, not noise)


class Driver:
    def __init__(self, spec: DriverSpec, vehicle: VehicleParams, model: str, lane: int,
                 lane_width_m: float, lanes: int, set_speed_mps: float, seed: int = 0):
        self.spec, self.p, self.model = spec, vehicle, model
        # the lane-keeping wander: three slow sinusoids of random phase, each a third of wander_m (so never more)
        phases = np.random.default_rng([seed, 31]).uniform(0.0, 2 * math.pi, 3) if spec.wander_m > 0 else ()
        self.wander = [(spec.wander_m / 3.0, 2 * math.pi / period, ph) for period, ph in zip(WANDER_PERIODS_S, phases)]
        self.w, self.lanes = lane_width_m, lanes
        self.lane = lane
        self.target = lane
        self.set_speed = set_speed_mps
        self.phase = Phase.KEEP
        self.t_phase = 0.0
        self.y_start = 0.0
        self.advice_since: float | None = None
        self.advice_side = 0
        self.advice_T = math.nan
        self.duration_s = spec.duration_s    # T_lc of the change in progress
        self.y_goal = 0.0
        self.changes = 0
        self.aborted = False
        self.abort_since: float | None = None   # since when the system says abort
        self.steer_started: list[float] = []    # when each lane change began to be steered (its onset)

    def on_advice(self, t: float, advised: bool, side: int, T_s: float = math.nan, abort: bool = False) -> None:
        """The system's advice (side +1 left, -1 right, planned duration T, or abort the change being steered);
        acted on after the reaction time."""
        if not abort:
            self.abort_since = None
        elif self.abort_since is None:
            self.abort_since = t
        if self.phase is Phase.KEEP and math.isfinite(T_s):
            self.advice_T = T_s
        if advised and side != 0:
            if self.advice_since is None or side != self.advice_side:
                self.advice_since, self.advice_side = t, side
        else:
            self.advice_since = None

    def _want_change(self, t: float) -> int:
        if self.phase is not Phase.KEEP:
            return 0
        s = self.spec
        if s.lane_change == "at_time" and self.changes == 0 and not self.aborted and t >= s.at_s:
            return 1 if s.direction == "left" else -1
        if (s.lane_change == "on_advice" and self.advice_since is not None and not self.aborted
                and t - self.advice_since >= s.reaction_s):
            return self.advice_side
        return 0

    def _track(self, y: float, psi: float, v: float, y_ref: float, vy_ref: float, ay_ref: float) -> float:
        """Front wheel angle giving y'' = ay_ref - w^2 (y - y_ref) - 2 w (y' - vy_ref)."""
        v = max(v, 1.0)
        ay = ay_ref - LANE_KEEP_OMEGA ** 2 * (y - y_ref) - 2 * LANE_KEEP_OMEGA * (v * math.sin(psi) - vy_ref)
        delta = ay / (v * yaw_rate_gain(self.p, self.model, v))
        return min(max(delta, -MAX_FRONT_WHEEL_RAD), MAX_FRONT_WHEEL_RAD)

    def _reference(self, tau: float) -> tuple[float, float, float]:
        """Minimum-jerk lateral path (position, speed, acceleration) at time tau into the steer."""
        g, T = self.spec.steer_gain, self.duration_s
        s = min(max(g * tau / T, 0.0), 1.0)
        dy = self.y_goal - self.y_start
        q = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
        dq = (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) * g / T
        ddq = (60 * s - 180 * s ** 2 + 120 * s ** 3) * (g / T) ** 2
        return self.y_start + dy * q, dy * dq, dy * ddq

    def _wander(self, t: float) -> tuple[float, float, float]:
        """The lane-keeping drift off the lane centre: position, speed, acceleration."""
        y = dy = ddy = 0.0
        for a, w, ph in self.wander:
            y += a * math.sin(w * t + ph)
            dy += a * w * math.cos(w * t + ph)
            ddy -= a * w * w * math.sin(w * t + ph)
        return y, dy, ddy

    def update(self, t: float, y: float, psi: float, v: float, vy_map: float) -> DriverOutput:
        side = self._want_change(t)
        if side:
            target = self.lane + side
            if 0 <= target < self.lanes:
                self.target, self.phase, self.t_phase = target, Phase.SIGNAL, t
                advised_T = self.spec.duration_from_advice and math.isfinite(self.advice_T)
                self.duration_s = self.advice_T if advised_T else self.spec.duration_s
        s = self.spec
        if (self.phase is Phase.SIGNAL and s.abort_on_advice and self.abort_since is not None
                and t - self.abort_since >= s.reaction_s):
            self.aborted, self.target, self.phase = True, self.lane, Phase.KEEP   # told before steering: stays
        if self.phase is Phase.SIGNAL and t - self.t_phase >= (s.signal_s if s.signal == "always" else 0.0):
            self.phase, self.t_phase = Phase.STEER, t
            self.steer_started.append(t)
            self.y_start, self.y_goal = lane_centre(self.lane, self.w), lane_centre(self.target, self.w)
        if self.phase is Phase.STEER:
            tau = t - self.t_phase
            ab = s.abort_at_progress
            told = s.abort_on_advice and self.abort_since is not None and t - self.abort_since >= s.reaction_s
            if not self.aborted and (told or ab is not None and s.steer_gain * tau / self.duration_s >= ab):
                # give up: back to the original lane's centre from the reference reached
                self.aborted, self.target, self.t_phase = True, self.lane, t
                self.y_start, self.y_goal, tau = self._reference(tau)[0], lane_centre(self.lane, self.w), 0.0
            delta = self._track(y, psi, v, *self._reference(tau))
            if s.steer_gain * tau >= self.duration_s:
                self.phase = Phase.SETTLE
        else:
            keep = self.target if self.phase is Phase.SETTLE else self.lane
            off, d_off, dd_off = self._wander(t) if self.phase is Phase.KEEP else (0.0, 0.0, 0.0)
            delta = self._track(y, psi, v, lane_centre(keep, self.w) + off, d_off, dd_off)
        if self.phase is Phase.SETTLE:
            e = y - lane_centre(self.target, self.w)
            if abs(e) < SETTLED_Y_M and abs(vy_map) < SETTLED_VY_MPS:
                self.phase, self.lane = Phase.KEEP, self.target
                self.changes += 0 if self.aborted else 1
                self.advice_since = None
        signalling = self.phase in (Phase.SIGNAL, Phase.STEER, Phase.SETTLE)
        if s.signal == "never":
            signalling = False
        elif s.signal == "late":          # the indicator comes signal_late_s after the steering starts
            signalling = signalling and (self.phase is Phase.SETTLE or
                                         (self.phase is Phase.STEER and t - self.t_phase >= s.signal_late_s))
        left = signalling and self.target > self.lane
        right = signalling and self.target < self.lane
        return DriverOutput(delta * self.p.steering_ratio, delta, self.set_speed, left, right)
