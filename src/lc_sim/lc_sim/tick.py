"""What lc_sim sends each tick, ROS-free: the messages of the plant's state (lc_sim.node publishes them, the
headless engine hands them to the controllers), the faults injected on them, the driver's reading of the
advice, and the run's figures for summary.json."""
from __future__ import annotations

from dataclasses import dataclass, field

from rosgraph_msgs.msg import Clock

from lc_common import contract as c
from lc_common.wiring import EVERY, Outputs

from .faults import FaultInjector
from .messages import driver_input, odometry
from .models import PSI
from .scenario import Scenario
from .viz import scene_markers
from .world import World


@dataclass
class Tick:
    t_ns: int
    messages: list = field(default_factory=list)       # [(Topic, message)] in publish order
    diags: list = field(default_factory=list)          # [contract.Diag]: the faults injected this tick
    skip_answers: bool = False                         # /sensing/objects dropped: nobody answers this tick


def tick_messages(w: World, sc: Scenario, faults: FaultInjector, wall_s: float, viz: bool,
                  how: Outputs = EVERY) -> Tick:
    """The tick at the world's time: /clock, /vehicle/odom (unless delayed: ``faults`` holds it),
    /driver/input, /sensing/objects (unless dropped), /sim/ground_truth and, with ``viz``, /viz/scene.
    ``how``: the object lists as messages (lc_sim's node) or passed on as samples (the headless engine)."""
    t_ns = int(round(w.t * 1e9))
    tick = Tick(t_ns)
    msgs = tick.messages
    stamp = c.to_stamp(t_ns)
    msgs.append((c.CLOCK, Clock(clock=stamp)))
    odom = odometry(t_ns, w.s, how)
    if not w.done and faults.delay_odom(odom, wall_s):
        tick.diags.append(c.Diag("fault:odom_delayed", f"/vehicle/odom sent {sc.faults.odom_delay_s * 1e3:g} ms "
                                                       "after its tick (injected)"))
    else:
        msgs.append((c.ODOM, odom))
    msgs.append((c.DRIVER, driver_input(t_ns, w.drv, how)))
    if sc.driver.person and w.t > c.PERSON_STALE_S and w.driver.stale(w.t) and not w.done:
        tick.diags.append(c.Diag("person:neutral", f"no input from the person for {c.PERSON_STALE_S:g} s "
                                                   "(page or lc_web gone quiet): no steering, indicators off"))
    dets = w.detections(sc.sensor)
    tick.skip_answers = not w.done and faults.drop_objects()
    if tick.skip_answers:
        tick.diags.append(c.Diag("fault:objects_dropped", "/sensing/objects not sent this tick (injected): no "
                                                          "controller answers it, the last force is held"))
    else:
        msgs.append((c.SENSING, how.emit(c.SENSING, c.ObjectList(t_ns, dets), _encode)))
    truth = w.ground_truth()
    msgs.append((c.TRUTH, how.emit(c.TRUTH, c.ObjectList(t_ns, truth), _encode)))
    if viz:
        msgs.append((c.VIZ, scene_markers(stamp, sc, truth, w.s[PSI])))
    return tick


def _encode(ol: c.ObjectList):
    return c.encode_objects(ol.t_ns, ol.objects)


def viz_due(w: World, steps_per_tick: int, tick_s: float, viz_period_s: float) -> bool:
    """/viz/scene goes out every ``viz_period_s`` (in ticks)."""
    every = max(1, int(round(viz_period_s / tick_s)))
    return (w.k // steps_per_tick) % every == 0


def advise_driver(w: World, advice: c.Advice) -> None:
    """The driver model reads /maneuver/advice (acts on it after its reaction time)."""
    w.driver.on_advice(w.t, advice.level == c.AdviceLevel.OK, advice.side, advice.T, advice.event == c.ABORT_EVENT)


def run_stats(w: World, sc: Scenario, tick_s: float, wall_s: float, late: dict, recorder_waits: int,
              faults: FaultInjector, latency_ms: dict) -> dict:
    """lc_sim's figures of the run (summary.json, /sim/result)."""
    return {"scenario": sc.name, "sim_duration_s": w.t, "wall_time_s": wall_s,
            "real_time_factor": (w.t / wall_s) if wall_s > 0 else None,
            "collision": None if w.collision is None else vars(w.collision),
            "late_answers": dict(late), "steps": w.k, "tick_s": tick_s, "failure": w.failure,
            "recorder_waits": recorder_waits, "faults": dict(faults.counts), "latency_ms": latency_ms,
            "traffic": w.traffic_stats()}
