"""Reactive traffic from SUMO (issue 18): neighbours that brake, accelerate, change lanes and cut in.

The ego stays in lc_sim's plant; SUMO drives everyone else.  One SUMO step per lc_sim tick
(``tick_s``), in lock-step, through libsumo (SUMO in this process, no socket):

1. the ego's pose and speed at the tick are pushed into SUMO (``moveToXY`` + ``setSpeed`` on a
   vehicle of its own type, SUMO's own driving of it off), and so is every scripted vehicle of the
   scenario (its closed-form motion, lc_sim.traffic): SUMO's drivers see them and react;
2. SUMO steps ``tick_s``;
3. SUMO's vehicles are read back (front-bumper position -> centre, heading, speed, acceleration)
   as the traffic rows of the next tick; the rows between two ticks (lc_sim's ``dt_s`` grid) are
   interpolated linearly, exact at the ticks.

The road is a straight edge written as plain XML into the run's work directory and converted
with SUMO's ``netconvert`` (not a shipped, opaque network): lane k's centre at
y = (k + 0.5) lane_width, x along the road, as lc_sim's map frame.  The traffic is placed at
t = 0 over ``behind_m`` .. ``ahead_m`` of the ego's start: per lane, bumper gaps drawn from the
scenario's seeded generator (exponential with the mean of ``density_veh_per_km_lane``, plus the
type's minimum gap); SUMO's own randomness (speed factors) has ``--seed`` = the scenario's seed.
The population is fixed (no vehicle enters or leaves: the road runs far beyond where anyone can
get in the scenario's time), so the rows keep their meaning over the run.

SUMO's SSM device rides on the ego (``--device.ssm``): its TTC / DRAC / PET conflicts are written
to ``ssm.xml`` in the work directory and summarised by ``ssm_summary``.
"""
from __future__ import annotations

import math
import os
import subprocess
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .traffic import lateral, motion


class SumoError(RuntimeError):
    pass


def sumo_home() -> str:
    """SUMO_HOME of the ``eclipse-sumo`` wheel (set, so SUMO validates its XML and finds its data)."""
    try:
        import sumo
    except ImportError as exc:       # the optional extra is missing
        raise SumoError("traffic.engine sumo needs SUMO: pip install -e '.[sumo]'") from exc
    os.environ.setdefault("SUMO_HOME", sumo.SUMO_HOME)
    return os.environ["SUMO_HOME"]


RAMP = {"accel_lane_m": 250.0, "vehicles": 8, "gap_m": 60.0, "speed_mps": 20.0}


def netconvert(work: Path, lanes: int, lane_width_m: float, x0_m: float, x1_m: float, speed_mps: float,
               onramp: dict | None = None) -> Path:
    """The straight road as plain XML (nodes, edges, connections) and SUMO's network of it (road.net.xml).

    Edges: ``a`` from x0 to x1, or with an on-ramp ``a`` to the merge, ``b`` along the acceleration lane (one lane
    more, to the right: our lane -1, y in [-w, 0]), ``c`` after it, and ``ramp``, one lane joining ``b``'s
    acceleration lane from the right (its lane ends: the ramp's vehicles must merge into lane 0)."""
    home = sumo_home()
    y, w = lanes * lane_width_m, lane_width_m      # the edges' line is the left border: lanes spread right
    nodes = {"start": x0_m, "end": x1_m}
    edges = []
    if onramp is None:
        edges.append(("a", "start", "end", lanes, ""))
        cons = []
    else:
        r = {**RAMP, **onramp}
        xm, xe = r["x_m"], r["x_m"] + r["accel_lane_m"]
        ramp_len = r["vehicles"] * r["gap_m"] + 100.0
        nodes.update({"merge": xm, "merge_end": xe})
        edges += [("a", "start", "merge", lanes, ""), ("b", "merge", "merge_end", lanes + 1, ""),
                  ("c", "merge_end", "end", lanes, "")]
        # the ramp runs 30 m right of the road, then joins at the merge (its lane centre onto lane -1's)
        shape = f'{xm - ramp_len:.3f},{-30.0 + 0.5 * w:.3f} {xm - 80.0:.3f},{-30.0 + 0.5 * w:.3f} {xm:.3f},0.000'
        edges.append(("ramp", "ramp_start", "merge", 1, f' shape="{shape}"'))
        cons = [("a", i, "b", i + 1) for i in range(lanes)] + [("ramp", 0, "b", 0)] + \
               [("b", i + 1, "c", i) for i in range(lanes)]
    node_xml = "".join(f'  <node id="{n}" x="{x:.3f}" y="{y:.3f}"/>\n' for n, x in nodes.items())
    if onramp is not None:
        node_xml += f'  <node id="ramp_start" x="{xm - ramp_len:.3f}" y="{-30.0 + 0.5 * w:.3f}"/>\n'
    (work / "road.nod.xml").write_text(f"<nodes>\n{node_xml}</nodes>\n")
    (work / "road.edg.xml").write_text("<edges>\n" + "".join(
        f'  <edge id="{e}" from="{a}" to="{b}" numLanes="{n}" speed="{speed_mps:.3f}" width="{w:.3f}" '
        f'spreadType="right"{extra}/>\n' for e, a, b, n, extra in edges) + "</edges>\n")
    (work / "road.con.xml").write_text("<connections>\n" + "".join(
        f'  <connection from="{a}" to="{b}" fromLane="{i}" toLane="{j}"/>\n' for a, i, b, j in cons)
        + "</connections>\n")
    net = work / "road.net.xml"
    cmd = [str(Path(home) / "bin" / "netconvert"), "--node-files", str(work / "road.nod.xml"),
           "--edge-files", str(work / "road.edg.xml"), "--connection-files", str(work / "road.con.xml"),
           "--output-file", str(net), "--offset.disable-normalization", "true", "--no-turnarounds", "true",
           "--no-warnings", "true"]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0 or not net.is_file():
        raise SumoError(f"netconvert failed ({proc.returncode}): {proc.stderr.strip()[-400:]}")
    return net


def _vtype(tid: str, length: float, width: float, params: dict | None = None, **attrs) -> str:
    extra = " ".join(f'{k}="{v}"' for k, v in attrs.items())
    inner = "".join(f'<param key="{k}" value="{v}"/>' for k, v in (params or {}).items())
    return f'  <vType id="{tid}" length="{length:.3f}" width="{width:.3f}" {extra}>{inner}</vType>\n'


def start_speeds(vehicles: list[tuple[int, float, float, float | None]], desired_mps: float, min_gap_m: float,
                 tau_s: float, decel_mps2: float) -> list[float]:
    """The speed of every (lane, centre x, length, speed or None) at t = 0: a given speed stays; a None one gets
    the largest speed up to ``desired_mps`` from which it can still stop behind its leader braking at
    ``decel_mps2`` after reacting for ``tau_s`` (the safe speed of Krauss's model, SUMO's default):
    v tau + v^2 / 2b <= gap - min_gap + v_leader^2 / 2b.  Worked from the front of each lane back, so a car
    behind a slow one is slow too; a speed from its own gap alone started fast cars behind crawling ones, and
    SUMO's drivers crashed into them in the first 2 s."""
    out: list[float | None] = [v for _, _, _, v in vehicles]
    b = decel_mps2
    for lane in {ln for ln, *_ in vehicles}:
        order = sorted((i for i, veh in enumerate(vehicles) if veh[0] == lane), key=lambda i: -vehicles[i][1])
        for front, i in zip([None] + order[:-1], order):
            if out[i] is not None:
                continue
            if front is None:
                out[i] = desired_mps
                continue
            _, x, length, _ = vehicles[i]
            _, xf, lf, _ = vehicles[front]
            gap = (xf - 0.5 * lf) - (x + 0.5 * length) - min_gap_m
            vl = float(out[front])
            reach = (b * tau_s) ** 2 + vl * vl + 2.0 * b * gap
            safe = -b * tau_s + math.sqrt(reach) if reach > 0.0 else 0.0
            out[i] = min(desired_mps, max(0.0, safe))
    return [float(v) for v in out]


class SumoTraffic:
    """The traffic rows of lc_sim.traffic.Traffic (x, v, a, y, vy, lane per step; ids, length, width),
    filled by SUMO as the run goes (``advance``)."""

    reactive = True

    def __init__(self, sc, dt: float, n_steps: int, tick_s: float, work_dir: Path, seed: int,
                 gui: bool = False):
        self.sc, self.spec, self.dt, self.tick = sc, sc.traffic, dt, tick_s
        self.every = max(1, int(round(tick_s / dt)))
        self.work = Path(work_dir)
        self.work.mkdir(parents=True, exist_ok=True)
        self.w, self.lanes = sc.lane_width_m, sc.lanes
        t = np.arange(n_steps + 1) * dt
        self.t = t
        rng = np.random.default_rng(seed)
        self.scripted = [v for v in sc.vehicles if not v.sumo]
        given = [v for v in sc.vehicles if v.sumo]          # placed by the scenario, driven by SUMO
        placed = self._place(rng)
        self.ramp = None if self.spec.onramp is None else {**RAMP, **self.spec.onramp}
        placed += [("ramp", float(i)) for i in range(self.ramp["vehicles"] if self.ramp else 0)]
        n_s, n_g, n_t = len(self.scripted), len(given), len(placed)
        self.n = n_s + n_g + n_t
        first = 1 + len(sc.vehicles)
        self.ids = np.array([v.id for v in self.scripted] + [v.id for v in given]
                            + list(range(first, first + n_t)), dtype=np.uint32)
        self.sumo_ids = [f"s{v.id}" for v in self.scripted] + [f"t{i}" for i in self.ids[n_s:]]
        sp = self.spec
        self.length = np.array([v.length_m for v in self.scripted] + [v.length_m for v in given]
                               + [sp.length_m] * n_t, dtype=float)
        self.width = np.array([v.width_m for v in self.scripted] + [v.width_m for v in given]
                              + [sp.width_m] * n_t, dtype=float)
        # (lane, centre x, speed or None = what its gap allows, length, width) of every SUMO-driven vehicle
        self.driven = [(v.lane, v.x_m, v.v_mps, v.length_m, v.width_m) for v in given] + \
                      [(lane, x, None, sp.length_m, sp.width_m) for lane, x in placed]
        shape = (n_steps + 1, self.n)
        self.x, self.v, self.a, self.y, self.vy = (np.zeros(shape) for _ in range(5))
        # the scripted vehicles' rows are their closed forms (they do not react: lc_sim.traffic)
        for j, s in enumerate(self.scripted):
            self.x[:, j], self.v[:, j], self.a[:, j] = motion(s, t)
            self.y[:, j], self.vy[:, j] = lateral(s, t, self.w)
        self.step_s: list[float] = []
        self._start(seed, gui)
        self._read(0)
        self.lane = np.floor(self.y / self.w).astype(np.int32)

    # -- set-up ------------------------------------------------------------------------
    def _place(self, rng: np.random.Generator) -> list[tuple[int, float]]:
        """(lane, centre x) of the SUMO vehicles at t = 0: gaps ~ length + min_gap + Exp(1000 / density - length -
        min_gap), so the mean spacing is 1000 / density."""
        sp, ego = self.spec, self.sc.ego
        mean = max(1000.0 / sp.density_veh_per_km_lane - sp.length_m - sp.min_gap_m, 0.1)
        # nobody within 2 m of a given vehicle, nor within 1.5 s of the ego in its lane (a start, not a crash)
        keep_out = [(v.lane, v.x_m, v.length_m, sp.min_gap_m + 2.0) for v in self.sc.vehicles]
        keep_out.append((ego.lane, ego.x_m, ego.length_m, max(sp.min_gap_m + 2.0, 1.5 * ego.v_mps)))
        out = []
        for lane in range(self.lanes):
            x = ego.x_m - sp.behind_m + rng.exponential(mean)
            while x < ego.x_m + sp.ahead_m:
                clear = all(lane != ln or abs(x - xo) > 0.5 * (sp.length_m + lo) + free
                            for ln, xo, lo, free in keep_out)
                if clear:
                    out.append((lane, x))
                x += sp.length_m + sp.min_gap_m + rng.exponential(mean)
        return out

    @staticmethod
    def _traffic_type(sp) -> dict:
        """SUMO's driver of the traffic: its car-following and lane-change models and their parameters."""
        return {"carFollowModel": sp.car_following, "accel": sp.accel_mps2, "decel": sp.decel_mps2,
                "tau": sp.tau_s, "minGap": sp.min_gap_m,
                "maxSpeed": f"{sp.desired_speed_mps * (1 + 4 * sp.speed_dev) + 1:.3f}",
                "desiredMaxSpeed": f"{sp.desired_speed_mps:.3f}", "speedFactor": f"normc(1,{sp.speed_dev},0.5,1.5)",
                "laneChangeModel": sp.lane_change_model, "lcAssertive": sp.lc_assertive,
                "lcSpeedGain": sp.lc_speed_gain, "lcCooperative": sp.lc_cooperative}

    def _start(self, seed: int, gui: bool) -> None:
        sc, sp = self.sc, self.spec
        sumo_home()
        reach = max([sc.ego.v_mps, sc.set_speed_mps, sp.desired_speed_mps * (1 + 4 * sp.speed_dev)]
                    + [v.v_mps for v in self.scripted]) + 10.0
        x0 = sc.ego.x_m - sp.behind_m - 500.0
        x1 = sc.ego.x_m + sp.ahead_m + reach * sc.duration_s + 1000.0
        net = netconvert(self.work, self.lanes, self.w, x0, x1, 70.0, self.ramp)
        if self.ramp is None:
            edges = [("a", x0, x1, 0)]
        else:
            xm, xe = self.ramp["x_m"], self.ramp["x_m"] + self.ramp["accel_lane_m"]
            edges = [("a", x0, xm, 0), ("b", xm, xe, 1), ("c", xe, x1, 0)]   # (edge, from, to, lane shift)

        def on_edge(lane: int, x_front: float) -> tuple[str, int, float]:
            """(route, SUMO lane, departPos) of a vehicle whose front is at x_front in our lane ``lane``."""
            for i, (e, a, b, shift) in enumerate(edges):
                if x_front < b or i == len(edges) - 1:
                    return f"r_{e}", lane + shift, x_front - a
            raise AssertionError("unreachable")

        ego = sc.ego
        types = (_vtype("traffic", sp.length_m, sp.width_m, **self._traffic_type(sp))
                 + _vtype("ego", ego.length_m, ego.width_m, {"has.ssm.device": "true"}, maxSpeed="70")
                 + "".join(_vtype(f"s{v.id}", v.length_m, v.width_m, maxSpeed="70") for v in self.scripted))
        # everyone departs at t = 0 where placed, without SUMO's insertion checks (the placement is ours): the
        # SUMO vehicles at the speed their gap and their leader's speed allow (start_speeds)
        rows = [("ego", "ego", *on_edge(ego.lane, ego.x_m + 0.5 * ego.length_m), ego.v_mps)]
        rows += [(f"s{v.id}", f"s{v.id}", *on_edge(v.lane, v.x_m + 0.5 * v.length_m), v.v_mps)
                 for v in self.scripted]
        others = [(v.lane, v.x_m, v.length_m, v.v_mps) for v in self.scripted] + \
                 [(ego.lane, ego.x_m, ego.length_m, ego.v_mps)]
        others += [(lane, x, length, v) for lane, x, v, length, _ in self.driven if lane != "ramp"]
        fixed = len(self.scripted) + 1       # the speeds of the driven ones (but the ramp's) follow, in order
        v_start = iter(start_speeds(others, sp.desired_speed_mps, sp.min_gap_m, sp.tau_s, sp.decel_mps2)[fixed:])
        types += "".join(_vtype(sid, length, width, **self._traffic_type(sp))
                         for sid, (_, _, v, length, width) in zip(self.sumo_ids[len(self.scripted):], self.driven)
                         if v is not None)
        for sid, (lane, x, v0, length, _) in zip(self.sumo_ids[len(self.scripted):], self.driven):
            if lane == "ramp":         # on the ramp, gap_m apart, the first 20 m before its end
                rows.append((sid, "traffic", "r_ramp", 0, -(20.0 + x * self.ramp["gap_m"]), self.ramp["speed_mps"]))
                continue
            # placed by us: the traffic's type; given by the scenario: its own size, SUMO's driver type
            tid = "traffic" if v0 is None else sid
            v0 = next(v_start)             # a given speed stays what it was (start_speeds)
            rows.append((sid, tid, *on_edge(lane, x + 0.5 * length), v0))
        (self.work / "types.add.xml").write_text(f"<additional>\n{types}</additional>\n")
        vehicles = "".join(f'  <vehicle id="{sid}" type="{tid}" route="{route}" depart="0" departLane="{lane}" '
                           f'departPos="{pos:.3f}" departSpeed="{v:.3f}" insertionChecks="none"/>\n'
                           for sid, tid, route, lane, pos, v in rows)
        names = [e for e, *_ in edges]
        routes = "".join(f'  <route id="r_{e}" edges="{" ".join(names[i:])}"/>\n' for i, e in enumerate(names))
        if self.ramp is not None:
            routes += '  <route id="r_ramp" edges="ramp b c"/>\n'
        (self.work / "routes.rou.xml").write_text(f"<routes>\n{routes}{vehicles}</routes>\n")
        args = ["sumo-gui" if gui else "sumo", "--net-file", str(net),
                "--additional-files", str(self.work / "types.add.xml"),
                "--route-files", str(self.work / "routes.rou.xml"),
                "--step-length", f"{self.tick:.6g}", "--begin", "0", "--seed", str(seed),
                "--lateral-resolution", "0.8" if sp.lane_change_model == "SL2015" else "0",
                "--collision.action", "warn", "--collision.check-junctions", "false",
                "--time-to-teleport", "-1", "--no-step-log", "true", "--duration-log.disable", "true",
                "--eager-insert", "true",
                "--default.action-step-length", f"{self.tick:.6g}",
                "--device.ssm.measures", "TTC DRAC PET", "--device.ssm.thresholds", "10.0 3.0 2.0",
                "--device.ssm.range", "100", "--device.ssm.file", str(self.work / "ssm.xml"),
                "--device.ssm.trajectories", "false", "--device.ssm.geo", "false",
                "--message-log", str(self.work / "sumo.log"), "--error-log", str(self.work / "sumo-errors.log")]
        if gui:
            import traci as api           # sumo-gui runs as its own process
            api.start([str(Path(sumo_home()) / "bin" / "sumo-gui")] + args[1:])
        else:
            import libsumo as api
            api.start(args)
        self.api = api
        veh = api.vehicle
        api.simulationStep()                  # everyone inserted where placed (SUMO time = lc_sim time + tick_s)
        missing = sorted(set(self.sumo_ids + ["ego"]) - set(veh.getIDList()))
        if missing:
            self.close()
            raise SumoError(f"SUMO could not insert {len(missing)} vehicle(s) ({', '.join(missing[:5])})")
        for sid in ["ego"] + [f"s{v.id}" for v in self.scripted]:
            veh.setSpeedMode(sid, 0)          # driven from outside: SUMO keeps no safety of its own for it
            veh.setLaneChangeMode(sid, 0)

    # -- the run -----------------------------------------------------------------------
    def _read(self, k: int) -> None:
        veh, j0 = self.api.vehicle, len(self.scripted)
        for j, sid in enumerate(self.sumo_ids[j0:], j0):
            xf, yf = veh.getPosition(sid)
            psi = math.radians(90.0 - veh.getAngle(sid))
            half = 0.5 * self.length[j]
            self.x[k, j], self.y[k, j] = xf - half * math.cos(psi), yf - half * math.sin(psi)
            self.v[k, j] = veh.getSpeed(sid) * math.cos(psi)
            self.a[k, j] = veh.getAcceleration(sid)

    def _push(self, sid: str, x: float, y: float, vx: float, vy: float, length: float) -> None:
        speed, psi = math.hypot(vx, vy), math.atan2(vy, vx)
        half = 0.5 * length
        self.api.vehicle.moveToXY(sid, "", -1, x + half * math.cos(psi), y + half * math.sin(psi),
                                  angle=90.0 - math.degrees(psi), keepRoute=2)
        self.api.vehicle.setSpeed(sid, speed)

    def advance(self, k: int, ego: np.ndarray) -> None:
        """Step k -> k + 1.  On a tick (k a multiple of tick_s / dt): the ego (a SENSING row, id 0) and the
        scripted vehicles at step k go into SUMO, SUMO steps one tick, its vehicles are the rows of the next
        tick; the steps in between are interpolated."""
        if k % self.every:
            return
        kk = min(k + self.every, len(self.t) - 1)
        self._push("ego", float(ego["x"]), float(ego["y"]), float(ego["vx"]), float(ego["vy"]), float(ego["length"]))
        for j, v in enumerate(self.scripted):
            self._push(f"s{v.id}", self.x[k, j], self.y[k, j], self.v[k, j], self.vy[k, j], v.length_m)
        t0 = time.perf_counter()
        self.api.simulationStep()
        self.step_s.append(time.perf_counter() - t0)
        j0 = len(self.scripted)
        if kk == k:
            return
        self._read(kk)
        self.vy[kk, j0:] = (self.y[kk, j0:] - self.y[k, j0:]) / (self.dt * (kk - k))
        for i in range(k + 1, kk):
            f = (i - k) / (kk - k)
            for arr in (self.x, self.v, self.a, self.y):
                arr[i, j0:] = (1 - f) * arr[k, j0:] + f * arr[kk, j0:]
            self.vy[i, j0:] = self.vy[kk, j0:]
        self.lane[k + 1:kk + 1, j0:] = np.floor(self.y[k + 1:kk + 1, j0:] / self.w).astype(np.int32)

    def close(self) -> None:
        """End SUMO (its SSM output is written now)."""
        api, self.api = getattr(self, "api", None), None
        if api is not None:
            try:
                api.close()
            except Exception:  # noqa: BLE001 - closing twice or after a failed start
                pass

    def stats(self) -> dict:
        st = np.array(self.step_s) if self.step_s else np.zeros(1)
        return {"engine": "sumo", "vehicles": len(self.driven), "steps": len(self.step_s),
                "step_ms_mean": float(st.mean() * 1e3), "step_ms_p99": float(np.percentile(st, 99) * 1e3),
                "work_dir": str(self.work)}


def ssm_summary(path: Path) -> dict:
    """SUMO's SSM output for the ego: the least TTC and PET and the largest DRAC over its conflicts
    (SUMO's definitions: TTC for vehicles on a collision course at their current speeds - the
    follower faster - in the same lane or crossing; DRAC the deceleration that avoids it)."""
    if not path.is_file():
        return {"conflicts": 0}
    root = ET.parse(path).getroot()
    out = {"conflicts": 0, "min_ttc_s": None, "max_drac_mps2": None, "min_pet_s": None, "min_ttc_with": None}
    for conf in root.iter("conflict"):
        if "ego" not in (conf.get("ego"), conf.get("foe")):
            continue
        out["conflicts"] += 1
        for tag, key, better in (("minTTC", "min_ttc_s", min), ("maxDRAC", "max_drac_mps2", max),
                                 ("PET", "min_pet_s", min)):
            el = conf.find(tag)
            if el is None or el.get("value") in (None, "NA"):
                continue
            val = float(el.get("value"))
            if out[key] is None or better(val, out[key]) == val:
                out[key] = val
                if key == "min_ttc_s":
                    out["min_ttc_with"] = conf.get("foe") if conf.get("ego") == "ego" else conf.get("ego")
    return out
