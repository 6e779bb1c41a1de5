"""RSS (Responsibility-Sensitive Safety) on a run's ground truth, with Intel's ad-rss (PyPI ``ad-rss``).

Each tick becomes an ad-rss world model of the structured multi-lane road:
- one ``RoadSegment`` whose lane segments are the road's lanes, listed left to right (ad-rss's lateral
  coordinate grows to the right, our map's y to the left);
- the ego and every vehicle within ``RANGE_M`` along the road, each with the lanes its body covers as
  occupied regions;
- one ``SameDirection`` constellation per vehicle.

``RssCheck.calculateProperResponse`` then gives, per vehicle, whether the situation is dangerous
(longitudinally and laterally unsafe at once), and the acceleration restriction the ego must keep to.

An **episode** is a run of dangerous ticks with one vehicle. Its **blame time** is its first tick, where the
situation turned from safe to dangerous. Who created it, by RSS's rule that the one whose action made a safe
situation unsafe is responsible:
- if the lateral distance became unsafe at the blame time (it was safe the tick before), the one moving
  toward the other faster laterally (the lane changer) created it;
- otherwise the longitudinal distance became unsafe, and the rear vehicle, the one that must keep the safe
  distance, created it.

The ego's response is **proper** when, from one response time after the blame time to the episode's end,
its longitudinal acceleration stayed within the restriction ad-rss returned (a tolerance of 0.1 m/s^2 for
the 50 ms tick).

Two parameter sets are reported (docs/regulation.md gives the reasons): ``default``, ad-rss's documented
starting values (CARLA's), and ``highway``, shorter response times for an attentive highway driver and a
system that answers in a tick.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lc_common import rules

RANGE_M = 150.0          # vehicles further along the road than this are not in the world model
STATE_FIELDS = ("x", "y", "vx", "vy", "length", "width")   # what scene() reads of each vehicle [m, m/s]
ACCEL_TOL_MPS2 = 0.1     # the ego's acceleration may exceed the restriction by this (one tick's lag)
LAT_STILL_MPS = 0.1      # a lateral speed toward the other below this is no lateral move (lane keeping wanders at
                         # a few cm/s): the ego is not the creator of a lateral danger it did not move into


@dataclass(frozen=True)
class RssParams:
    """One vehicle's RSS dynamics (positive magnitudes, SI)."""
    response_s: float
    lon_accel_max: float
    lon_brake_min: float
    lon_brake_max: float
    lon_brake_min_correct: float
    lat_accel_max: float
    lat_brake_min: float
    margin_m: float


#: ad-rss's documented starting values (doc/ad_rss/Appendix-ParameterDiscussion.md, CARLA's defaults)
DEFAULT = {"ego": RssParams(1.0, 3.5, 4.0, 8.0, 3.0, 0.2, 0.8, 0.1),
           "other": RssParams(2.0, 3.5, 4.0, 8.0, 3.0, 0.2, 0.8, 0.1)}
#: highway: the ego's system answers within 0.5 s, another driver on the highway within 1 s (attentive,
#: foot over the pedal), the rear car brakes at least 6 m/s^2 when it must (a firm stop on dry asphalt);
#: acceleration during the response at ISO 15622's 2 m/s^2; lateral as the defaults
def _of(d: dict) -> RssParams:
    """lc_common.rules' highway set (the regulation profile's too) as ad-rss dynamics."""
    return RssParams(d["rho_s"], d["a_acc"], d["b_min"], d["b_max"], 4.0, d["a_lat"], d["b_lat"], rules.RSS_MU_M)


HIGHWAY = {"ego": _of(rules.RSS_HIGHWAY_EGO), "other": _of(rules.RSS_HIGHWAY_OTHER)}
PARAMETER_SETS = {"default": DEFAULT, "highway": HIGHWAY}
#: the intermediate steps of ad-rss's unstructured trajectory sets (its documented defaults)
UNSTRUCTURED_STEPS = {f"vehicle_{k}": n for k, n in (("front_intermediate_yaw_rate_change_ratio_steps", 4),
                                                      ("back_intermediate_yaw_rate_change_ratio_steps", 0),
                                                      ("brake_intermediate_acceleration_steps", 3),
                                                      ("continue_forward_intermediate_acceleration_steps", 0),
                                                      ("continue_forward_intermediate_yaw_rate_change_ratio_steps", 0))}
UNSTRUCTURED_STEPS.update({f"pedestrian_{k}_steps": 0 for k in (
    "continue_forward_intermediate_heading_change_ratio", "continue_forward_intermediate_acceleration",
    "brake_intermediate_acceleration", "front_intermediate_heading_change_ratio",
    "back_intermediate_heading_change_ratio")})


def available() -> bool:
    try:
        import ad_rss  # noqa: F401
    except ImportError:
        return False
    return True


def _dynamics(ad, p: RssParams):
    P = ad.physics
    d = ad.rss.world.RssDynamics()
    d.response_time = P.Duration(p.response_s)
    d.alpha_lon.accel_max = P.Acceleration(p.lon_accel_max)
    d.alpha_lon.brake_min = P.Acceleration(-p.lon_brake_min)
    d.alpha_lon.brake_max = P.Acceleration(-p.lon_brake_max)
    d.alpha_lon.brake_min_correct = P.Acceleration(-p.lon_brake_min_correct)
    d.alpha_lat.accel_max = P.Acceleration(p.lat_accel_max)
    d.alpha_lat.brake_min = P.Acceleration(-p.lat_brake_min)
    d.lateral_fluctuation_margin = P.Distance(p.margin_m)
    d.max_speed_on_acceleration = P.Speed(100.0)
    d.min_longitudinal_safety_distance = P.Distance(0.0)
    # the unstructured settings are not used on a structured road, but ad-rss refuses a model without them
    u = d.unstructured_settings
    u.drive_away_max_angle, u.vehicle_yaw_rate_change = P.Angle(2.0), P.AngularAcceleration(0.3)
    u.vehicle_min_radius, u.vehicle_trajectory_calculation_step = P.Distance(3.5), P.Duration(0.2)
    u.pedestrian_turning_radius = P.Distance(2.0)
    for name, steps in UNSTRUCTURED_STEPS.items():
        setattr(u, name, steps)
    return d


class RssJudge:
    """ad-rss over one run: ``tick`` per ground-truth row; ``episodes()`` afterwards."""

    def __init__(self, lanes: int, lane_width_m: float, params: dict = HIGHWAY):
        import ad_rss as ad
        ad.rss.core.setLogLevel("off")         # its info log narrates every dangerous state
        self.ad, self.lanes, self.w = ad, lanes, lane_width_m
        self.ego_dyn, self.other_dyn = _dynamics(ad, params["ego"]), _dynamics(ad, params["other"])
        self.check = ad.rss.core.RssCheck()
        self.k = 0
        self.rows: list[dict] = []     # per tick: {id: (lon_safe, lat_safe, dangerous)}, restriction

    def _object(self, oid: int, ego: bool, x: float, y: float, vx: float, vy: float, length: float, width: float,
                x0: float, road_len: float):
        P, W = self.ad.physics, self.ad.rss.world
        Value, Speed, Distance = P.ParametricValue, P.Speed, P.Distance
        o = W.Object()
        o.object_id = oid
        o.object_type = W.ObjectType.EgoVehicle if ego else W.ObjectType.OtherVehicle
        w = self.w
        right_of_left = self.lanes * w - y           # ad-rss: lateral from the road's left edge, to the right
        lat_lo, lat_hi = right_of_left - 0.5 * width, right_of_left + 0.5 * width
        lon_lo, lon_hi = (x - 0.5 * length - x0) / road_len, (x + 0.5 * length - x0) / road_len
        lon_min, lon_max = min(max(lon_lo, 0.0), 1.0), min(max(lon_hi, 0.0), 1.0)
        regions = o.occupied_regions
        for seg in range(self.lanes):                # segment seg spans [seg w, (seg + 1) w] from the left edge
            a, b = max(lat_lo, seg * w), min(lat_hi, (seg + 1) * w)
            if b <= a:
                continue
            r = W.OccupiedRegion()
            r.segment_id = seg
            lat, lon = r.lat_range, r.lon_range
            lat.minimum = Value((a - seg * w) / w)
            lat.maximum = Value((b - seg * w) / w)
            lon.minimum = Value(lon_min)
            lon.maximum = Value(lon_max)
            regions.append(r)
        # lateral speed in ad-rss's frame (to the right)
        vel, st = o.velocity, o.state
        vel.speed_lon_min = vel.speed_lon_max = Speed(max(vx, 0.0))
        vel.speed_lat_min = vel.speed_lat_max = Speed(-vy)
        st.center_point.x = Distance(x)
        st.center_point.y = Distance(y)
        st.dimension.length = Distance(length)
        st.dimension.width = Distance(width)
        st.speed_range.minimum = st.speed_range.maximum = Speed(max(math.hypot(vx, vy), 0.0))
        st.yaw = P.Angle(0.0)
        st.yaw_rate = P.AngularVelocity(0.0)
        st.steering_angle = P.Angle(0.0)
        return o

    def scene(self, ego: dict, others: list[dict]) -> tuple:
        """One tick's road segment, ego object and other objects in ad-rss's types: they do not depend on the
        parameter set (the dynamics go on the constellations), so ``judge_run`` builds them once per tick for
        both sets (Boost.Python copies them into each world model)."""
        W, P = self.ad.rss.world, self.ad.physics
        near = [o for o in others if abs(o["x"] - ego["x"]) <= RANGE_M]
        xs = [ego["x"]] + [o["x"] for o in near]
        x0 = min(xs) - 50.0
        road_len = max(xs) - min(xs) + 100.0
        road = W.RoadSegment()
        road.type = W.RoadSegmentType.Normal
        for seg in range(self.lanes):
            ls = W.LaneSegment()
            ls.id = seg
            ls.length.minimum = ls.length.maximum = P.Distance(road_len)
            ls.width.minimum = ls.width.maximum = P.Distance(self.w)
            ls.driving_direction = W.LaneDrivingDirection.Positive
            road.lane_segments.append(ls)
        e = self._object(0, True, **{k: ego[k] for k in STATE_FIELDS}, x0=x0, road_len=road_len)
        objs = [self._object(int(o["id"]), False, **{k: o[k] for k in STATE_FIELDS}, x0=x0, road_len=road_len)
                for o in near]
        return road, e, objs

    def tick(self, scene: tuple) -> None:
        """One tick of ``scene()``'s road and objects (of this judge or one with the same road)."""
        ad, W = self.ad, self.ad.rss.world
        road, e, objs = scene
        self.k += 1
        world = W.WorldModel()
        world.time_index = self.k
        world.default_ego_vehicle_rss_dynamics = self.ego_dyn
        for obj in objs:
            c = W.Constellation()
            c.constellation_type = W.ConstellationType.SameDirection
            c.ego_vehicle = e
            c.object = obj
            c.ego_vehicle_rss_dynamics = self.ego_dyn
            c.object_rss_dynamics = self.other_dyn
            c.ego_vehicle_road.append(road)
            world.constellations.append(c)
        situation, states = ad.rss.core.RssSituationSnapshot(), ad.rss.state.RssStateSnapshot()
        resp = ad.rss.state.ProperResponse()
        ok = self.check.calculateProperResponse(world, situation, states, resp)
        row = {"ok": bool(ok), "by": {}, "lon_max": None}
        if ok:
            for st in states.individual_responses:
                lon = bool(st.longitudinal_state.is_safe)
                lat = bool(ad.rss.state.isLateralSafe(st))
                row["by"][int(st.object_id)] = (lon, lat, bool(ad.rss.state.isDangerous(st)),
                                                float(st.longitudinal_state.rss_state_information.safe_distance.toBaseType),
                                                float(st.longitudinal_state.rss_state_information.current_distance.toBaseType))
            row["lon_max"] = resp.acceleration_restrictions.longitudinal_range.maximum.toBaseType
        self.rows.append(row)

    # -- after the run ---------------------------------------------------------------------------
    def episodes(self, t: np.ndarray, ego: dict, others: dict, response_s: float) -> list[dict]:
        """The dangerous episodes of the run (``t``, ``ego`` and ``others`` the ticks given to ``tick``, as
        arrays), each with its creator and whether the ego's response was proper."""
        out = []
        ids = sorted({i for r in self.rows for i in r["by"]})
        for vid in ids:
            o = others[vid]
            k = 0
            n = len(self.rows)
            while k < n:
                st = self.rows[k]["by"].get(vid)
                if st is None or not st[2]:
                    k += 1
                    continue
                k0 = k
                while k < n and (self.rows[k]["by"].get(vid) or (0, 0, False))[2]:
                    k += 1
                prev = self.rows[k0 - 1]["by"].get(vid) if k0 > 0 else None
                out.append(self._episode(vid, k0, k, prev, t, ego, o, response_s))
        return sorted(out, key=lambda e: (e["start_s"], e["vehicle"]))

    def _episode(self, vid, k0, k1, prev, t, ego, o, response_s) -> dict:
        if prev is None:
            by, how = "start", "at the start"
        elif prev[1]:                        # laterally safe the tick before: a lateral move made it dangerous
            rel = np.sign(o["y"][k0] - ego["y"][k0]) or 1.0
            ego_toward, other_toward = ego["vy"][k0] * rel, -o["vy"][k0] * rel
            by = "ego" if ego_toward >= other_toward and ego_toward >= LAT_STILL_MPS else "other"
            how = "lateral"
        else:                                # longitudinally: the rear vehicle must keep the safe distance
            by, how = ("other" if o["x"][k0] < ego["x"][k0] else "ego"), "longitudinal"
        # the ego's proper response: within the restriction from one response time after the blame time
        ks = [k for k in range(k0, k1) if t[k] >= t[k0] + response_s - 1e-9]
        lim = [self.rows[k]["lon_max"] for k in ks]
        proper = None if not ks else bool(all(ego["ax"][k] <= m + ACCEL_TOL_MPS2 for k, m in zip(ks, lim)))
        return {"vehicle": int(vid), "start_s": float(t[k0]), "end_s": float(t[k1 - 1]), "ticks": int(k1 - k0),
                "created_by": by, "how": how, "ego_proper": proper,
                "least_margin_m": float(min(self.rows[k]["by"][vid][4] - self.rows[k]["by"][vid][3]
                                            for k in range(k0, k1)))}


def judge_run(series: dict, lanes: int, lane_width_m: float) -> dict | None:
    """RSS over a run's ground truth with both parameter sets: {set: {dangerous_ticks, episodes, by creator}};
    None when ad-rss is not installed."""
    if not available() or len(series.get("t", ())) == 0:
        return None
    t, ego, others = series["t"], series["ego"], series["others"]
    out = {}
    judges = {name: RssJudge(lanes, lane_width_m, params) for name, params in PARAMETER_SETS.items()}
    first = next(iter(judges.values()))
    # the columns as Python floats once (the values float() of each element would give), not per tick
    ego_cols = {f: np.asarray(ego[f], dtype=float).tolist() for f in STATE_FIELDS}
    other_cols = {vid: {f: np.asarray(o[f], dtype=float).tolist() for f in STATE_FIELDS} for vid, o in others.items()}
    for k in range(len(t)):
        e = {f: ego_cols[f][k] for f in STATE_FIELDS}
        near = [{"id": vid, **{f: o[f][k] for f in STATE_FIELDS}}
                for vid, o in other_cols.items() if math.isfinite(o["x"][k])]
        scene = first.scene(e, near)              # the same road and objects for every parameter set
        for judge in judges.values():
            judge.tick(scene)
    for name, params in PARAMETER_SETS.items():
        judge = judges[name]
        eps = judge.episodes(t, ego, others, params["ego"].response_s)
        out[name] = {"dangerous_ticks": sum(1 for r in judge.rows for s in r["by"].values() if s[2]),
                     "episodes": eps,
                     "ego_created": sum(1 for e in eps if e["created_by"] == "ego"),
                     "ego_lateral": sum(1 for e in eps if e["created_by"] == "ego" and e["how"] == "lateral"),
                     "other_created": sum(1 for e in eps if e["created_by"] == "other"),
                     "at_start": sum(1 for e in eps if e["created_by"] == "start"),
                     "ego_improper": sum(1 for e in eps if e["ego_proper"] is False)}
    return out
