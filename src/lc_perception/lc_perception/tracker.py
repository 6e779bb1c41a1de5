"""Multi-object tracker: gating, global-nearest-neighbour association, track
management, lane assignment with hysteresis and the roles the thesis needs.

The sensor's ids are not used (a real sensor swaps them): detections are
associated to tracks by the Mahalanobis distance of the innovation, gated with a
chi-square bound, and assigned globally (Hungarian algorithm).  A track is born
tentative, confirmed after ``n_confirm`` hits and deleted after ``n_delete``
consecutive misses (one miss for a tentative track).

Roles (thesis Fig. 3.3): vehicle a is the nearest vehicle ahead in the ego's lane;
in each adjacent lane the nearest vehicle ahead and the nearest behind are the
candidates for vehicle b ("ahead" = centre ahead of the ego's centre).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from lc_common.road import RoadParams, lane_centre, lane_index, merging_into
from lc_common.contract import PERCEPTION_DTYPE, Role
from lc_common.params import param

from . import kalman as kf

# The output layout (PERCEPTION_DTYPE) and the role codes (Role) are the contract's (lc_common.contract).


@dataclass(frozen=True)
class TrackerParams:
    motion_model: str = param("ca", choices=("ca", "cv"), doc="constant acceleration or constant velocity")
    q_long: float = param(0.5, "m^2/s^5 (ca) or m^2/s^3 (cv)", 1e-6, 100.0, "process noise along the road")
    q_lat: float = param(0.05, "m^2/s^3", 1e-6, 100.0, "process noise across the road")
    sigma_pos_m: float = param(0.3, "m", 0.01, 10.0, "measurement noise, position")
    sigma_vel_mps: float = param(0.2, "m/s", 0.01, 10.0, "measurement noise, speed")
    sigma_accel0_mps2: float = param(1.0, "m/s^2", 0.01, 10.0, "initial acceleration uncertainty")
    gate_chi2: float = param(16.0, "", 1.0, 1000.0, "Mahalanobis gate (chi-square, 4 dof; 16 ~ 99.7 %)")
    n_confirm: int = param(3, "", 1, 50, "hits before a track is confirmed (published)")
    n_delete: int = param(5, "", 1, 100, "consecutive misses before a confirmed track is deleted")
    lane_hysteresis_m: float = param(0.3, "m", 0.0, 2.0, "a track changes lane this far past the boundary")
    coast_s: float = param(0.1, "s", 0.0, 1.0, "a refused or missing detection list (or odometry) is bridged by "
                                               "the prediction, the output not degraded, up to this long after the "
                                               "last valid one")
    max_objects: int = param(64, "", 1, 4096, "detections per frame tracked: the nearest to the ego (the rest "
                                              "are reported as overload:objects)")


class Tracker:
    def __init__(self, p: TrackerParams, road: RoadParams = RoadParams()):
        self.p, self.road = p, road
        self.m = kf.MODELS[p.motion_model]
        self.H = self.m.H()
        self.R = np.diag([p.sigma_pos_m ** 2, p.sigma_pos_m ** 2, p.sigma_vel_mps ** 2, p.sigma_vel_mps ** 2])
        n = self.m.n
        self.x = np.zeros((0, n))
        self.P = np.zeros((0, n, n))
        self.ids = np.zeros(0, dtype=np.int64)
        self.hits = np.zeros(0, dtype=np.int64)
        self.misses = np.zeros(0, dtype=np.int64)
        self.lane = np.zeros(0, dtype=np.int64)
        self.size = np.zeros((0, 2))
        self.t_ns: int | None = None
        self.next_id = 1
        self._aq: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    # -- one frame --------------------------------------------------------------------
    def predict(self, t_ns: int) -> None:
        """Advance every track to t by the motion model (a frame without a valid measurement: nothing is
        missed, nothing deleted)."""
        if self.t_ns is not None:
            if t_ns <= self.t_ns:
                raise ValueError(f"time went backwards: {t_ns} ns after {self.t_ns} ns")
            dt = (t_ns - self.t_ns) * 1e-9
            if len(self.x):
                self.x, self.P = kf.predict(self.x, self.P, *self._model_of(dt))
        self.t_ns = t_ns

    def _model_of(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """A and Q for a step dt (eq. 4.2.3, 4.2.5): the same few steps every frame, so computed once each."""
        aq = self._aq.get(dt)
        if aq is None:
            if len(self._aq) > 64:
                self._aq.clear()
            aq = self._aq[dt] = (kf.transition(self.m, dt), kf.process_noise(self.m, dt, self.p.q_long, self.p.q_lat))
        return aq

    def step(self, t_ns: int, det: np.ndarray) -> None:
        """Predict to t, associate ``det`` (fields x, y, vx, vy, length, width), update, manage."""
        self.predict(t_ns)
        z = np.column_stack([det["x"], det["y"], det["vx"], det["vy"]]) if len(det) else np.zeros((0, 4))
        rows, cols = self._associate(z)
        if len(rows):
            self.x[rows], self.P[rows] = kf.update(self.x[rows], self.P[rows], z[cols], self.H, self.R)
            self.size[rows] = 0.7 * self.size[rows] + 0.3 * np.column_stack([det["length"][cols], det["width"][cols]])
        hit = np.zeros(len(self.x), dtype=bool)
        hit[rows] = True
        self.hits[hit] += 1
        self.misses[hit] = 0
        self.misses[~hit] += 1
        keep = ~((self.misses >= self.p.n_delete) | ((self.hits < self.p.n_confirm) & (self.misses >= 1)))
        self._select(keep)
        unmatched = np.ones(len(z), dtype=bool)
        unmatched[cols] = False
        new = np.flatnonzero(unmatched)
        self._birth(z[new], det[new] if len(new) else det[:0])
        self._assign_lanes()

    def _associate(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if len(self.x) == 0 or len(z) == 0:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        nu, _, Si = kf.innovations(self.x, self.P, z, self.H, self.R)
        d2 = kf.mahalanobis2(nu, Si)
        big = 1e9
        cost = np.where(d2 <= self.p.gate_chi2, d2, big)
        r, c = linear_sum_assignment(cost)
        ok = cost[r, c] < big
        return r[ok], c[ok]

    def _select(self, keep: np.ndarray) -> None:
        for name in ("x", "P", "ids", "hits", "misses", "lane", "size"):
            setattr(self, name, getattr(self, name)[keep])

    def _birth(self, z: np.ndarray, det: np.ndarray) -> None:
        if len(z) == 0:
            return
        m, p, k = self.m, self.p, len(z)
        x = np.zeros((k, m.n))
        x[:, m.ix], x[:, m.iy], x[:, m.ivx], x[:, m.ivy] = z[:, 0], z[:, 1], z[:, 2], z[:, 3]
        d = np.zeros(m.n)
        d[[m.ix, m.iy]] = p.sigma_pos_m ** 2
        d[[m.ivx, m.ivy]] = p.sigma_vel_mps ** 2
        if m.iax is not None:
            d[m.iax] = p.sigma_accel0_mps2 ** 2
        self.x = np.vstack([self.x, x])
        self.P = np.concatenate([self.P, np.repeat(np.diag(d)[None], k, axis=0)])
        self.ids = np.concatenate([self.ids, np.arange(self.next_id, self.next_id + k)])
        self.next_id += k
        self.hits = np.concatenate([self.hits, np.ones(k, dtype=np.int64)])
        self.misses = np.concatenate([self.misses, np.zeros(k, dtype=np.int64)])
        self.lane = np.concatenate([self.lane, np.full(k, -1)])
        self.size = np.vstack([self.size, np.column_stack([det["length"], det["width"]])])

    def _assign_lanes(self) -> None:
        w, hyst = self.road.lane_width_m, self.p.lane_hysteresis_m
        y = self.x[:, self.m.iy]
        raw = np.clip(np.floor(y / w), 0, self.road.lanes - 1).astype(np.int64)
        # beyond the road's outer lines (an on-ramp's acceleration lane, a hard shoulder): lane -1, in no role
        off = (y < -hyst) | (y > self.road.lanes * w + hyst)
        raw = np.where(off, -1, raw)
        centre = lane_centre(self.lane, w)
        stay = (self.lane >= 0) & (np.abs(y - centre) <= 0.5 * w + hyst) & ~off
        self.lane = np.where(stay, self.lane, raw)

    # -- outputs ------------------------------------------------------------------------
    def confirmed(self) -> np.ndarray:
        return self.hits >= self.p.n_confirm

    def objects(self, ego_x: float | None = None, ego_y: float | None = None) -> np.ndarray:
        """Confirmed tracks as the /perception/objects structured array, roles filled in."""
        c = self.confirmed()
        m = self.m
        out = np.zeros(int(c.sum()), dtype=PERCEPTION_DTYPE)
        x, P = self.x[c], self.P[c]
        out["id"] = self.ids[c]
        out["x"], out["y"], out["vx"], out["vy"] = x[:, m.ix], x[:, m.iy], x[:, m.ivx], x[:, m.ivy]
        out["ax"] = x[:, m.iax] if m.iax is not None else 0.0
        out["length"], out["width"] = self.size[c, 0], self.size[c, 1]
        out["lane"] = self.lane[c]
        out["var_x"], out["var_y"] = P[:, m.ix, m.ix], P[:, m.iy, m.iy]
        out["var_vx"], out["var_vy"] = P[:, m.ivx, m.ivx], P[:, m.ivy, m.ivy]
        if ego_x is not None:
            ego_lane = lane_index(ego_y, self.road.lane_width_m, self.road.lanes)
            out["role"] = assign_roles(out["x"], out["lane"], ego_x, ego_lane, out["y"], out["vy"], self.road)
        return out

    def track_state(self, track_id: int) -> tuple[np.ndarray, np.ndarray]:
        """Mean and covariance of one track (for ``kalman.predict_horizon``)."""
        i = int(np.flatnonzero(self.ids == track_id)[0])
        return self.x[i].copy(), self.P[i].copy()


def assign_roles(x: np.ndarray, lane: np.ndarray, ego_x: float, ego_lane: int, y: np.ndarray | None = None,
                 vy: np.ndarray | None = None, road: RoadParams | None = None) -> np.ndarray:
    """Role codes: a (the ego's lane: by the centre, thesis Fig. 3.3), and the nearest ahead/behind in the lanes
    left (+1) and right (-1), counting a car that merges into that lane from the one beyond it (D45,
    lc_common.road.merging_into; given y, vy and the road)."""
    roles = np.zeros(len(x), dtype=np.uint8)
    for side, target, ahead_role, behind_role in ((0, ego_lane, Role.A, None),
                                                  (1, ego_lane + 1, Role.LEFT_AHEAD, Role.LEFT_BEHIND),
                                                  (-1, ego_lane - 1, Role.RIGHT_AHEAD, Role.RIGHT_BEHIND)):
        if target < 0:
            continue           # lane -1 is off the road (the tracker's lane of a vehicle beyond the outer line)
        in_lane = merging_into(lane, y, vy, target, side, road) if side and road is not None else lane == target
        ahead = in_lane & (x >= ego_x)
        if ahead.any():
            roles[np.flatnonzero(ahead)[np.argmin(x[ahead])]] = ahead_role
        behind = in_lane & (x < ego_x)
        if behind_role is not None and behind.any():
            roles[np.flatnonzero(behind)[np.argmax(x[behind])]] = behind_role
    return roles
