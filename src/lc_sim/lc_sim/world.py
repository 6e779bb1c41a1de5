"""The simulated highway, ROS-free: ego plant, traffic, driver, sensor, collisions.

``World.step(force_n)`` advances one fixed step ``dt`` with the longitudinal force
held (zero-order hold) and the driver steering; the node calls it between
lock-step ticks.  Everything random comes from one seeded generator, so the same
scenario and seed give the same run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from lc_common.road import lane_index
from lc_common.contract import SENSING_DTYPE, TRUTH_DTYPE

from .driver import Driver, DriverOutput
from lc_common.vehicle import VehicleParams

from .models import PSI, V, VY, X, Y, longitudinal_accel, rk4_step
from .scenario import Scenario, SensorSpec
from .traffic import Traffic



@dataclass
class Collision:
    t_s: float
    a: int
    b: int

    def __str__(self) -> str:
        who = "ego" if self.a == 0 else f"vehicle {self.a}"
        return f"collision at t = {self.t_s:.2f} s between {who} and vehicle {self.b}"


def rect_corners(x, y, psi, length, width) -> np.ndarray:
    """(4, 2) corners of a rectangle centred at (x, y) with heading psi."""
    c, s = math.cos(psi), math.sin(psi)
    hl, hw = 0.5 * length, 0.5 * width
    local = np.array([[hl, hw], [hl, -hw], [-hl, -hw], [-hl, hw]])
    rot = np.array([[c, -s], [s, c]])
    return local @ rot.T + np.array([x, y])


def rects_overlap(ca: np.ndarray, cb: np.ndarray) -> bool:
    """Separating-axis test of two convex quadrilaterals given by their corners."""
    for corners in (ca, cb):
        for i in range(2):
            edge = corners[i + 1] - corners[i]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = ca @ axis, cb @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def traffic_overlap(x: np.ndarray, y: np.ndarray, length: np.ndarray, width: np.ndarray) -> tuple[int, int] | None:
    """The first pair (i, j) of axis-aligned footprints centred at (x, y) that overlap (touching is not
    overlapping), or None.  Sorted along the road, a vehicle can only overlap its neighbours within the
    longest length, so this looks at a few offsets of the sorted order, not at all n^2 pairs."""
    n = len(x)
    if n < 2:
        return None
    o = np.argsort(x, kind="stable")
    xo, yo, lo, wo = x[o], y[o], length[o], width[o]
    reach = float(length.max())
    for off in range(1, n):
        dx = xo[off:] - xo[:-off]
        if not (dx < reach).any():
            return None
        hit = (dx < 0.5 * (lo[off:] + lo[:-off])) & (np.abs(yo[off:] - yo[:-off]) < 0.5 * (wo[off:] + wo[:-off]))
        if hit.any():
            m = int(np.flatnonzero(hit)[0])
            return int(o[m]), int(o[m + off])
    return None


class World:
    def __init__(self, sc: Scenario, vehicle: VehicleParams, lateral_model: str, seed: int, tick_s: float = 0.05,
                 work_dir: str = "", sumo_gui: bool = False):
        self.sc, self.p = sc, vehicle
        self.model = sc.lateral_model or lateral_model
        self.dt = sc.dt_s
        self.n_steps = int(round(sc.duration_s / sc.dt_s))
        self.k = 0
        self.s = np.zeros(6)
        self.s[X], self.s[Y], self.s[V] = sc.ego.x_m, sc.lane_center_m(sc.ego.lane), sc.ego.v_mps
        self.a_ego = 0.0
        if sc.traffic.engine == "sumo":
            import tempfile
            from .sumo import SumoTraffic
            work = Path(work_dir) if work_dir else Path(tempfile.mkdtemp(prefix="lc_sim_sumo_"))
            self.traffic = SumoTraffic(sc, sc.dt_s, self.n_steps, tick_s, work, seed, sumo_gui)
        else:
            self.traffic = Traffic(sc.vehicles, sc.dt_s, self.n_steps, sc.lane_width_m, vehicle, sc.lanes, tick_s)
        self.cc = None
        if sc.controller == "cc_driver":          # R157's careful driver drives the ego, in its lane
            from .ccdriver import CcDriver
            from .scenario import DriverSpec
            self.cc = CcDriver(sc.lane_width_m)
            sc = replace(sc, driver=DriverSpec())
        elif sc.controller == "cc_takeover":      # the system and the driver's steering until it perceives a risk
            from .ccdriver import CcDriver
            self.cc = CcDriver(sc.lane_width_m)
        if sc.driver.person:
            from .person import PersonDriver
            self.driver = PersonDriver(vehicle, sc.set_speed_mps)
        else:
            self.driver = Driver(sc.driver, vehicle, self.model, sc.ego.lane, sc.lane_width_m, sc.lanes,
                                 sc.set_speed_mps, seed=seed)
        self.drv = self.driver.update(0.0, self.s[Y], 0.0, self.s[V], 0.0)
        self.rng = np.random.default_rng(seed)
        self.collision: Collision | None = None
        self.failure: str | None = None

    def close(self) -> None:
        """End the traffic engine (SUMO writes its SSM output then)."""
        self.traffic.close()

    def traffic_stats(self) -> dict:
        """The engine, and with SUMO its step time and SSM figures (after ``close``)."""
        st = self.traffic.stats()
        if st["engine"] == "sumo":
            from .sumo import ssm_summary
            st["ssm"] = ssm_summary(Path(st["work_dir"]) / "ssm.xml")
        return st

    @property
    def t(self) -> float:
        return self.k * self.dt

    @property
    def done(self) -> bool:
        return self.k >= self.n_steps or self.collision is not None or self.failure is not None

    def ego_lane(self) -> int:
        return lane_index(self.s[Y], self.sc.lane_width_m, self.sc.lanes)

    def ego_velocity_map(self) -> tuple[float, float]:
        c, sn = math.cos(self.s[PSI]), math.sin(self.s[PSI])
        return self.s[V] * c - self.s[VY] * sn, self.s[V] * sn + self.s[VY] * c

    def step(self, force_n: float) -> None:
        """Advance one dt with ``force_n`` held and the driver steering."""
        if self.done:
            return
        vy_map = self.ego_velocity_map()[1]
        self.drv: DriverOutput = self.driver.update(self.t, self.s[Y], self.s[PSI], self.s[V], vy_map)
        if self.cc is not None:                   # the careful driver's pedal, not the system's command
            force_n = self._cc_force(force_n)
        self.a_ego = longitudinal_accel(self.p, self.s[V], force_n)
        s = rk4_step(self.p, self.model, self.s, force_n, self.drv.front_wheel_rad, self.dt)
        if not np.all(np.isfinite(s)):
            # never integrate on with NaN: end the run and say where (the input is in the bag)
            self.failure = f"ego state became non-finite at t = {self.t:.2f} s (force {force_n} N)"
            return
        if self.traffic.reactive:   # ACC-driven or SUMO traffic reacts to everyone's state at this step, the ego's too
            vx, vy = self.ego_velocity_map()
            self.traffic.advance(self.k, np.array((0, self.s[X], self.s[Y], vx, vy, self.sc.ego.length_m,
                                                   self.sc.ego.width_m), dtype=SENSING_DTYPE))
        self.s = s
        self.k += 1
        self._check_collisions()
        if self.sc.driver.person and not 0.0 <= self.s[Y] <= self.sc.lanes * self.sc.lane_width_m:
            # a person can steer anywhere (a driver model keeps to its lanes): off the road the run is over
            self.failure = f"the ego left the road at t = {self.t:.2f} s (y = {self.s[Y]:.2f} m)"

    def _cc_force(self, system_force_n: float) -> float:
        """The careful driver's force; under ``cc_takeover`` the system's until the driver first perceives a risk
        (so the run is the system's, bit for bit, up to that tick: the counterfactual starts where it diverges)."""
        tr, k = self.traffic, self.k
        others = [(int(tr.ids[j]), float(tr.x[k][j]), float(tr.y[k][j]), float(tr.v[k][j]), float(tr.length[j]))
                  for j in range(len(tr.ids))]
        a = self.cc.accel(self.t, self.dt, self.s[X], self.s[Y], self.s[V], self.sc.ego.length_m, others)
        if self.sc.controller == "cc_takeover" and not self.cc.perceived:
            return system_force_n
        p = self.p
        return (p.mass_kg * a + p.damping_n_s_per_m * self.s[V]) / p.transmission_c     # eq. 2.1.1 inverted

    def _check_collisions(self) -> None:
        tr, k = self.traffic, self.k
        if tr.n == 0:
            return
        xs, ys = tr.x[k], tr.y[k]
        # broad phase, vectorised: bounding circles
        r_ego = 0.5 * math.hypot(self.sc.ego.length_m, self.sc.ego.width_m)
        r_tr = 0.5 * np.hypot(tr.length, tr.width)
        near = np.hypot(xs - self.s[X], ys - self.s[Y]) < r_ego + r_tr
        if near.any():
            ce = rect_corners(self.s[X], self.s[Y], self.s[PSI], self.sc.ego.length_m, self.sc.ego.width_m)
            for j in np.flatnonzero(near):
                if rects_overlap(ce, rect_corners(xs[j], ys[j], 0.0, tr.length[j], tr.width[j])):
                    self.collision = Collision(self.t, 0, int(tr.ids[j]))
                    return
        # traffic against traffic: overlapping footprints (axis-aligned, as above).  Not "same lane": SUMO's
        # sublane model keeps two cars side by side over one lane's centre during a change, which is no crash.
        hit = traffic_overlap(xs, ys, tr.length, tr.width)
        if hit is not None:
            i, j = hit
            self.collision = Collision(self.t, int(tr.ids[i]), int(tr.ids[j]))

    def ground_truth(self) -> np.ndarray:
        """Every vehicle including the ego (id 0), true state, map frame."""
        tr, k = self.traffic, self.k
        out = np.zeros(tr.n + 1, dtype=TRUTH_DTYPE)
        vx, vy = self.ego_velocity_map()
        out[0] = (0, self.s[X], self.s[Y], vx, vy, self.a_ego, self.sc.ego.length_m, self.sc.ego.width_m,
                  self.ego_lane())
        if tr.n:
            out["id"][1:], out["x"][1:], out["y"][1:] = tr.ids, tr.x[k], tr.y[k]
            out["vx"][1:], out["vy"][1:], out["ax"][1:] = tr.v[k], tr.vy[k], tr.a[k]
            out["length"][1:], out["width"][1:], out["lane"][1:] = tr.length, tr.width, tr.lane[k]
        return out

    def detections(self, sensor: SensorSpec) -> np.ndarray:
        """Object-level detections of the traffic: range-limited, noisy, with dropouts."""
        tr, k = self.traffic, self.k
        n = tr.n
        # draws happen for every vehicle every call, so the random stream does not depend on geometry
        keep_draw = self.rng.random(n)
        noise = self.rng.standard_normal((n, 4))
        dx, dy = tr.x[k] - self.s[X], tr.y[k] - self.s[Y]
        keep = (np.hypot(dx, dy) <= sensor.range_m) & (keep_draw >= sensor.dropout_p)
        out = np.zeros(int(keep.sum()), dtype=SENSING_DTYPE)
        out["id"] = tr.ids[keep]
        out["x"] = tr.x[k][keep] + sensor.noise_pos_m * noise[keep, 0]
        out["y"] = tr.y[k][keep] + sensor.noise_pos_m * noise[keep, 1]
        out["vx"] = tr.v[k][keep] + sensor.noise_vel_mps * noise[keep, 2]
        out["vy"] = tr.vy[k][keep] + sensor.noise_vel_mps * noise[keep, 3]
        out["length"], out["width"] = tr.length[keep], tr.width[keep]
        if sensor.nan_p > 0:     # drawn only when asked for: other scenarios keep their random stream
            out["x"][self.rng.random(len(out)) < sensor.nan_p] = np.nan
        return out
