"""Traffic vehicles: a constant acceleration or a piecewise-linear speed profile, and
at most one lane change (a cut-in) on a minimum-jerk lateral profile.  Those do not
react to anyone, so their whole motion is known in closed form and is evaluated on the
simulation grid at once, vectorised.

A vehicle with ``acc`` is driven by its own ACC instead: lc_acc's ``AccCore`` (the
thesis's chapter 2 cruise / approach / constant-time-gap law and state machine), through
its public constructor and ``update()`` only, fed the true positions of everyone, on the
point-mass plant of eq. 2.1.1, stepped with the simulation every ``tick_s`` (the graph's
control period; ``Traffic.advance``).  This is what a platoon of ACC vehicles is made of.  With a
``to_lane`` its lane change is scripted as any cutter's (on time, or by its gap rule) and its ACC keeps the
speed: it brakes for whoever is ahead in the lanes it covers (lc_acc's D34), the ego too once it moves in
behind it (issue 30: a cutter a real driver would recognise).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from lc_common.contract import SENSING_DTYPE
from lc_common.road import RoadParams, lane_centre
from lc_common.vehicle import VehicleParams

from .models import V, X, rk4_step

from .scenario import VehicleSpec


def speed_knots(spec: VehicleSpec) -> tuple[np.ndarray, np.ndarray]:
    """Knots (t, v) of the speed profile, starting at (0, v_mps)."""
    pts = list(spec.speed_profile)
    if not pts or pts[0][0] > 0.0:
        pts.insert(0, (0.0, spec.v_mps))
    t = np.array([p[0] for p in pts], dtype=float)
    v = np.array([p[1] for p in pts], dtype=float)
    return t, v


def motion(spec: VehicleSpec, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact x(t), v(t), a(t) on the times ``t`` (ascending, t >= 0)."""
    if spec.speed_profile:
        tk, vk = speed_knots(spec)
        # distance at each knot: integral of the piecewise-linear speed (trapezoids are exact)
        xk = np.concatenate([[0.0], np.cumsum(0.5 * (vk[1:] + vk[:-1]) * np.diff(tk))])
        v = np.interp(t, tk, vk)
        seg = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, len(tk) - 1)
        slope = np.zeros(len(tk))
        slope[:-1] = np.diff(vk) / np.diff(tk)
        a = np.where(t < tk[-1], slope[seg], 0.0)
        x = spec.x_m + xk[seg] + 0.5 * (vk[seg] + v) * (t - tk[seg])
        return x, v, a
    a0 = spec.accel_mps2 or 0.0
    if a0 < 0.0:
        t_stop = spec.v_mps / -a0
        tc = np.minimum(t, t_stop)
        v = spec.v_mps + a0 * tc
        x = spec.x_m + spec.v_mps * tc + 0.5 * a0 * tc * tc
        a = np.where(t < t_stop, a0, 0.0)
        return x, v, a
    v = spec.v_mps + a0 * t
    x = spec.x_m + spec.v_mps * t + 0.5 * a0 * t * t
    return x, v, np.full_like(t, a0)


def lateral(spec: VehicleSpec, t: np.ndarray, lane_width_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact y(t), vy(t): the lane centre, the change to ``to_lane`` at a constant lateral speed
    (``lateral_vy_mps``), or the minimum-jerk change
    y0 + dy (10 s^3 - 15 s^4 + 6 s^5), s = (t - t0) / T clipped to [0, 1]."""
    y0 = lane_centre(spec.lane, lane_width_m)
    if spec.to_lane is None:
        return np.full_like(t, y0), np.zeros_like(t)
    dy = lane_centre(spec.to_lane, lane_width_m) - y0
    if spec.lateral_vy_mps is not None:      # constant lateral speed (R157's cut-ins): y linear in t
        T = abs(dy) / spec.lateral_vy_mps
        s = np.clip((t - spec.lane_change_at_s) / T, 0.0, 1.0)
        inside = (t >= spec.lane_change_at_s) & (t < spec.lane_change_at_s + T)
        return y0 + dy * s, np.where(inside, np.sign(dy) * spec.lateral_vy_mps, 0.0)
    T = spec.lane_change_s
    s = np.clip((t - spec.lane_change_at_s) / T, 0.0, 1.0)
    y = y0 + dy * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
    vy = dy * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / T
    return y, vy


class Traffic:
    """All traffic vehicles' motion on the step grid ``k * dt``, k = 0..n_steps.

    Rows of ACC-driven vehicles beyond the current step are filled by ``advance`` (``reactive``)."""

    @property
    def reactive(self) -> bool:
        return bool(self.acc) or bool(self.pending)

    def close(self) -> None:
        pass

    def stats(self) -> dict:
        return {"engine": "scripted"} | ({"gap_rule_started_s": self.started} if self.started else {})

    def __init__(self, specs: tuple, dt: float, n_steps: int, lane_width_m: float,
                 vehicle: VehicleParams | None = None, lanes: int = 2, tick_s: float = 0.05):
        self.specs = specs
        self.dt = dt
        self.n = len(specs)
        t = np.arange(n_steps + 1) * dt
        self.x = np.zeros((n_steps + 1, self.n))
        self.v = np.zeros_like(self.x)
        self.a = np.zeros_like(self.x)
        self.y = np.zeros_like(self.x)
        self.vy = np.zeros_like(self.x)
        self.t, self.lane_width_m = t, lane_width_m
        for j, s in enumerate(specs):
            self.x[:, j], self.v[:, j], self.a[:, j] = motion(s, t)
            # a cutter with a gap rule keeps its lane until the rule lets it go (advance)
            keep = dataclasses.replace(s, to_lane=None) if s.gap_rule is not None else s
            self.y[:, j], self.vy[:, j] = lateral(keep, t, lane_width_m)
        self.pending = [j for j, s in enumerate(specs) if s.gap_rule is not None]
        self.started: dict[int, float] = {}      # id -> when a gap-ruled cutter began its change
        self.ids = np.array([s.id for s in specs], dtype=np.uint32)
        # the lane a vehicle is in at each step: the one its centre is over
        self.lane = np.floor(self.y / lane_width_m).astype(np.int32)
        self.length = np.array([s.length_m for s in specs], dtype=float)
        self.width = np.array([s.width_m for s in specs], dtype=float)
        self.acc = [j for j, s in enumerate(specs) if s.acc_time_gap_s is not None]
        if self.acc:
            self._setup_acc(vehicle, RoadParams(lanes, lane_width_m), tick_s)

    def _setup_acc(self, vehicle: VehicleParams | None, road: RoadParams, tick_s: float) -> None:
        # lc_acc only when a scenario has ACC traffic: the plant borrows the controller's core, not the node
        from lc_acc.core import AccCore, AccInput, AccParams, AccState
        from lc_common.params import build
        self.vehicle = vehicle or VehicleParams()
        self.every = max(1, int(round(tick_s / self.dt)))
        self.cores, self.force, self._input = {}, {}, AccInput
        self._objs = np.zeros(self.n + 1, dtype=SENSING_DTYPE)   # reused every step
        options = AccParams().time_gap_options_s
        for j in self.acc:
            s = self.specs[j]
            h = s.acc_time_gap_s
            # the traffic brakes for whoever is alongside in its lane (the thesis's lead, not D48's passing: a
            # car that drives on past an ego straddling its lane would change every ACC-traffic scenario)
            p = build(AccParams, {"time_gap_s": h, "time_gap_options_s": sorted(set(options) | {h}),
                                  "pass_alongside": False})
            # a formed platoon starts FOLLOWing: no cruise transient at t = 0
            core = AccCore(p, dataclasses.replace(self.vehicle, length_m=s.length_m, width_m=s.width_m),
                           self.every * self.dt, road, AccState.FOLLOW if s.acc_following else AccState.CRUISE)
            self.cores[j], self.force[j] = core, 0.0
            self.x[:, j], self.v[:, j], self.a[:, j] = s.x_m, s.v_mps, 0.0   # until advance() fills them

    def _gap_ok(self, j: int, k: int, ego: np.ndarray) -> bool:
        """The gap rule of cutter j at step k: nobody in the target lane alongside it, and the nearest vehicle
        behind it there (the ego too) at least ``time_gap_s`` behind (bumper to bumper over its speed) and, if
        faster, able to match its speed within the gap braking at ``decel_mps2`` or less: dv^2 / (2 gap)."""
        spec = self.specs[j]
        h, decel = spec.gap_rule
        xs = np.append(self.x[k], float(ego["x"]))
        ys = np.append(self.y[k], float(ego["y"]))
        vs = np.append(self.v[k], float(ego["vx"]))
        ls = np.append(self.length, float(ego["length"]))
        rear_c = xs[j] - 0.5 * ls[j]
        worst = None
        for m in range(len(xs)):
            if m == j or int(np.floor(ys[m] / self.lane_width_m)) != spec.to_lane:
                continue
            if abs(xs[m] - xs[j]) < 0.5 * (ls[m] + ls[j]):
                return False                                        # alongside
            gap = rear_c - (xs[m] + 0.5 * ls[m])
            if gap > 0 and (worst is None or gap < worst[0]):
                worst = (gap, vs[m])
        if worst is None:
            return True
        gap, v_f = worst
        dv = v_f - vs[j]
        return gap >= h * v_f and (dv <= 0 or dv * dv / (2.0 * gap) <= decel)

    def _start_change(self, j: int, k: int) -> None:
        spec = dataclasses.replace(self.specs[j], lane_change_at_s=k * self.dt)
        self.y[k:, j], self.vy[k:, j] = lateral(spec, self.t[k:], self.lane_width_m)
        self.lane[k:, j] = np.floor(self.y[k:, j] / self.lane_width_m).astype(np.int32)
        self.pending.remove(j)
        self.started[int(spec.id)] = round(k * self.dt, 9)

    def _set_speed(self, j: int, t: float) -> float:
        """An ACC car's set speed: its ``acc.set_speed_mps``, or with a ``speed_profile`` the profile's speed at t
        (a driver who speeds up, and whose ACC still brakes for whoever is ahead: accelerating_b_reactive)."""
        spec = self.specs[j]
        if not spec.speed_profile:
            return spec.acc_set_speed_mps
        tk, vk = speed_knots(spec)
        return float(np.interp(t, tk, vk))

    def advance(self, k: int, ego: np.ndarray) -> None:
        """Step k -> k + 1 of the ACC-driven vehicles, from everyone's state at step k.

        ``ego`` is one SENSING_FIELDS row (id 0) of the ego at step k.  Each ACC car sees
        the true positions of all others; its force is held over its control period.  A cutter with a gap rule
        whose time has come starts its change at step k if the rule holds (its rows from k on are rewritten)."""
        for j in list(self.pending):
            if k * self.dt >= self.specs[j].lane_change_at_s - 1e-9 and self._gap_ok(j, k, ego):
                self._start_change(j, k)
        if not self.acc:
            return
        objs = self._objs
        objs[0] = ego
        objs["id"][1:], objs["x"][1:], objs["y"][1:] = self.ids, self.x[k], self.y[k]
        objs["vx"][1:], objs["vy"][1:] = self.v[k], self.vy[k]
        objs["length"][1:], objs["width"][1:] = self.length, self.width
        for j in self.acc:
            if k % self.every == 0:
                others = np.delete(objs, j + 1)
                out = self.cores[j].update(self._input(k * self.dt, self.x[k, j], self.y[k, j], self.v[k, j],
                                                    self._set_speed(j, k * self.dt), others))
                self.force[j] = out.force_n
            st = np.array([self.x[k, j], self.y[k, j], 0.0, self.v[k, j], 0.0, 0.0])
            st = rk4_step(self.vehicle, "point_mass", st, self.force[j], 0.0, self.dt)
            self.a[k, j] = self.a[k + 1, j] = (st[V] - self.v[k, j]) / self.dt   # k + 1: held until its step
            self.x[k + 1, j], self.v[k + 1, j] = st[X], st[V]
