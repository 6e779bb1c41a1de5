"""A vehicle stack in the test process: the five controller nodes as real processes in ``latest`` mode, a
point-mass ego (eq. 2.1.1 with the shipped vehicle.yaml) and a scripted lead at 20 Hz wall clock, publishers
with rclpy's default QoS as a foreign stack makes them, and a hook that replaces or adds messages per tick (a
faulty publisher on the bus).

Self-contained on purpose: it builds every message from the ROS types and numpy, not from lc_common's
contract, and starts the nodes by their modules and params files, so the same harness measures any commit
(issue 15's before/after figures).
"""
from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from harness import shutdown_ros

NODES = ("lc_perception", "lc_maneuver", "lc_planner", "lc_mpc", "lc_acc")
MASS_KG, DAMPING, C_TRANS = 1569.0, 25.0, 1.0           # bringup/params/vehicle.yaml (eq. 2.1.1)
TICK_S = 0.05
SENSING_FIELDS = (("id", 6, 4), ("x", 8, 8), ("y", 8, 8), ("vx", 8, 8), ("vy", 8, 8), ("length", 8, 8),
                  ("width", 8, 8))                      # name, PointField datatype, size


def repo_of_nodes() -> Path:
    import lc_acc
    return Path(lc_acc.__file__).resolve().parents[3]


def shared_files(node: str) -> list[str]:
    """The shared params files ``node`` reads, as the repository's own bringup graph says (NodeSpec.shared now,
    NodeSpec.vehicle at older commits)."""
    from lc_run import topology as graph
    spec = next(s for s in graph.CONTROLLERS if s.name == node)
    if hasattr(spec, "shared"):
        return [f"{name}.yaml" for name in spec.shared]
    return ["vehicle.yaml"] if getattr(spec, "vehicle", False) else []


def sensing_cloud(header, rows, *, fields=SENSING_FIELDS, row_step_extra=0):
    """A /sensing/objects cloud of (id, x, y, vx, vy, length, width) rows (``fields`` may be damaged)."""
    from sensor_msgs.msg import PointCloud2, PointField
    fmt = {1: "i1", 2: "u1", 3: "<i2", 4: "<u2", 5: "<i4", 6: "<u4", 7: "<f4", 8: "<f8"}
    dt = np.dtype([(n, fmt[d]) for n, d, _ in fields])
    a = np.zeros(len(rows), dtype=dt)
    for i, r in enumerate(rows):
        a[i] = tuple(r[: len(fields)])
    m = PointCloud2(header=header, height=1, width=len(rows), is_bigendian=False, point_step=dt.itemsize,
                    is_dense=True)
    off = 0
    for n, d, _ in fields:
        m.fields.append(PointField(name=n, offset=off, datatype=d, count=1))
        off += np.dtype(fmt[d]).itemsize
    m.row_step = dt.itemsize * len(rows) + row_step_extra
    m.data = a.tobytes()
    return m


@dataclass
class Tick:
    """What the plant publishes this tick, for the hook to change: ``odom``, ``driver``, ``sensing`` (None =
    not published), ``extra`` [(topic, msg)] published too; ``invalid``: the inputs of this tick are invalid
    (the ego must not accelerate on them)."""
    k: int
    t_s: float
    odom: object
    driver: object
    sensing: object
    lead_x: float = 0.0
    extra: list = field(default_factory=list)
    invalid: bool = False


@dataclass
class Record:
    t: list = field(default_factory=list)
    v: list = field(default_factory=list)
    gap: list = field(default_factory=list)
    accel: list = field(default_factory=list)      # applied by the plant this tick
    invalid: list = field(default_factory=list)
    stamp_of_tick: list = field(default_factory=list)
    applied: list = field(default_factory=list)    # the stamp of the command the plant applied this tick
    commands: list = field(default_factory=list)   # (stamp ns, force N, v of the plant when it arrived)
    diags: list = field(default_factory=list)      # (name, message)
    states: list = field(default_factory=list)

    def diag_names(self) -> set[str]:
        return {n for n, _ in self.diags}


class PointMassStack:
    def __init__(self, workdir: Path, overrides: dict[str, list[str]] | None = None, publisher_qos: str = "default"):
        """``publisher_qos``: "default" (rclpy's: reliable, volatile) or "graph" (reliable, transient-local:
        what the nodes needed before issue 17 item 1)."""
        from harness import claim_own_domain
        from lc_common.rosnode import ros_environment
        self.domain, self._lock = claim_own_domain()
        self.env = ros_environment() | {"ROS_DOMAIN_ID": str(self.domain)}
        self._saved = dict(os.environ)
        os.environ.update(self.env)
        (workdir / "logs").mkdir(parents=True, exist_ok=True)
        self.procs: dict[str, subprocess.Popen] = {}
        self.start(workdir, overrides or {})
        import rclpy
        from rclpy.qos import QoSProfile
        self.rclpy = rclpy
        rclpy.init()
        self.node = rclpy.create_node("point_mass_vehicle")
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
        from geometry_msgs.msg import WrenchStamped
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import Joy, PointCloud2
        from std_msgs.msg import String
        from rclpy.qos import DurabilityPolicy
        qos = QoSProfile(depth=10) if publisher_qos == "default" else \
            QoSProfile(depth=1000, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pubs = {"/vehicle/odom": self.node.create_publisher(Odometry, "/vehicle/odom", qos),
                     "/driver/input": self.node.create_publisher(Joy, "/driver/input", qos),
                     "/sensing/objects": self.node.create_publisher(PointCloud2, "/sensing/objects", qos),
                     "/mpc/cmd": self.node.create_publisher(WrenchStamped, "/mpc/cmd", qos),
                     "/maneuver/request": self.node.create_publisher(DiagnosticStatus, "/maneuver/request", qos)}
        self.rec = Record()
        self.force: float | None = None
        self.force_stamp = 0
        self.v = 0.0
        sub_qos = QoSProfile(depth=100)
        self.node.create_subscription(WrenchStamped, "/control/cmd", self._on_cmd, sub_qos)
        self.node.create_subscription(DiagnosticArray, "/diagnostics",
                                      lambda m: self.rec.diags.extend((s.name, s.message) for s in m.status), sub_qos)
        self.node.create_subscription(String, "/acc/state", lambda m: self.rec.states.append(m.data), sub_qos)

    def start(self, workdir: Path, overrides: dict[str, list[str]]) -> None:
        """The five nodes, each its own process, as docs/interfaces.md starts them by hand."""
        params = repo_of_nodes() / "bringup" / "params"
        for name in NODES:
            cmd = [sys.executable, "-m", f"{name}.node", "--ros-args", "--params-file", str(params / f"{name}.yaml")]
            for shared in shared_files(name):
                cmd += ["--params-file", str(params / shared)]
            cmd += ["-p", "input_sync:=latest"] + [a for o in overrides.get(name, []) for a in ("-p", o)]
            if name == "lc_mpc":
                cmd += ["-p", "mpc.time_limit_s:=0.02"]
            log = open(workdir / "logs" / f"{name}.log", "w")
            self.procs[name] = subprocess.Popen(cmd, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                                stdin=subprocess.DEVNULL, start_new_session=True)

    def _on_cmd(self, m) -> None:
        self.force = m.wrench.force.x
        self.force_stamp = m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
        self.rec.commands.append((m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec, self.force, self.v))

    def header(self, dt_s: float = 0.0, frame: str = "map"):
        from std_msgs.msg import Header
        h = Header(frame_id=frame)
        ns = self.node.get_clock().now().nanoseconds + int(dt_s * 1e9)
        h.stamp.sec, h.stamp.nanosec = divmod(ns, 1_000_000_000)
        return h

    def dead(self) -> dict[str, int]:
        return {n: p.returncode for n, p in self.procs.items() if p.poll() is not None}

    def wait_ready(self, timeout_s: float = 60.0) -> None:
        """Until every node subscribes to the plant's three inputs (the five read odometry)."""
        end = time.monotonic() + timeout_s
        while self.pubs["/vehicle/odom"].get_subscription_count() < 5 or \
                self.pubs["/sensing/objects"].get_subscription_count() < 1 or \
                self.pubs["/driver/input"].get_subscription_count() < 3:
            assert time.monotonic() < end and not self.dead(), f"the nodes did not subscribe; dead: {self.dead()}"
            self.rclpy.spin_once(self.node, timeout_sec=0.05)
        t = time.monotonic() + 1.5
        while time.monotonic() < t:
            self.rclpy.spin_once(self.node, timeout_sec=0.02)

    def run(self, seconds: float, hook=None, v0: float = 20.0, gap0_m: float = 30.0, lead_v: float = 20.0,
            set_speed: float = 25.0, y: float = 1.85):
        """Drive for ``seconds``: ego from v0, a lead gap0_m ahead (bumper to bumper, both 4.8 m long) at lead_v.
        ``hook(tick)`` may change what is published.  Returns the Record."""
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import Joy
        x, self.v, xl = 0.0, v0, gap0_m + 4.8
        t_next = time.monotonic()
        for k in range(int(round(seconds / TICK_S))):
            od = Odometry(header=self.header(-0.01), child_frame_id="base_link")
            od.pose.pose.position.x, od.pose.pose.position.y = x, y
            od.pose.pose.orientation.w = 1.0
            od.twist.twist.linear.x = self.v
            drv = Joy(header=self.header(-0.01, "base_link"), axes=[0.0, set_speed], buttons=[0, 0])
            hdr = self.header()
            tick = Tick(k, k * TICK_S, od, drv, sensing_cloud(hdr, [(1, xl, y, lead_v, 0.0, 4.8, 1.8)]), xl)
            if hook is not None:
                hook(tick, self)
            for topic, msg in (("/vehicle/odom", tick.odom), ("/driver/input", tick.driver)):
                if msg is not None:
                    self.pubs[topic].publish(msg)
            for topic, msg in tick.extra:
                self.pubs[topic].publish(msg)
            self.rclpy.spin_once(self.node, timeout_sec=0.005)
            if tick.sensing is not None:
                self.pubs["/sensing/objects"].publish(tick.sensing)
            # the plant: the newest command, eq. 2.1.1 (m dv/dt = c u - b v), held over the tick
            f = self.force if self.force is not None else DAMPING * self.v
            a = (C_TRANS * f - DAMPING * self.v) / MASS_KG
            r = self.rec
            r.t.append(k * TICK_S)
            r.v.append(self.v)
            r.gap.append(xl - x - 4.8)
            r.accel.append(a)
            r.invalid.append(tick.invalid)
            r.stamp_of_tick.append(hdr.stamp.sec * 1_000_000_000 + hdr.stamp.nanosec)
            r.applied.append(self.force_stamp)
            x, self.v, xl = x + self.v * TICK_S, max(self.v + a * TICK_S, 0.0), xl + lead_v * TICK_S
            t_next += TICK_S
            while time.monotonic() < t_next:
                self.rclpy.spin_once(self.node, timeout_sec=max(0.0, min(0.01, t_next - time.monotonic())))
        return self.rec

    def close(self) -> dict[str, int]:
        """Stop the nodes (SIGINT); their exit codes."""
        shutdown_ros(self.node, self.rclpy, self._saved)
        for p in self.procs.values():
            if p.poll() is None:
                p.send_signal(2)
        codes = {}
        for n, p in self.procs.items():
            try:
                codes[n] = p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                codes[n] = p.wait()
        if self._lock is not None:
            self._lock.close()
        return codes
