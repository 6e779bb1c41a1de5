"""Issue 17: the controllers on a plant they were not built with, through ``bringup/run_stack.py``.

The plant is not lc_sim: a kinematic bicycle (x' = v cos psi, y' = v sin psi, psi' = v tan(delta) / L) with its
own mass (1.15 x vehicle.yaml's) and resistance (rolling 180 N + aero 0.35 v^2, not eq. 2.1.1's b v), on a road of
3 lanes of 4 m given to run_stack as a road file, publishing with rclpy's default QoS at 20 Hz wall clock.  A
scripted driver follows a slower car, and changes lanes when the advice says so (indicator, then steering to the
target lane's centre).  Asserted: the acceleration the ego shows stays inside the bounds, the following time gap is
the selected 1.5 s on this plant (the resistance observer), the least time gap to the car ahead, the change
completes and lc_acc leaves LANE_CHANGE, and run_stack stops cleanly on SIGINT."""
import math
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from harness import REPO, shutdown_ros
from stackharness import PointMassStack, sensing_cloud

pytestmark = pytest.mark.graph

LANE_W = 4.0
MASS_T = 1.15 * 1569.0
L_WB = 2.72                     # a + b of vehicle.yaml


def resistance_n(v):
    return 180.0 + 0.35 * v * v


class BicycleStack(PointMassStack):
    """The stack started by run_stack.py (one process), the plant a bicycle with its own mass and resistance."""

    def start(self, workdir, overrides):
        """``overrides["run_stack"]``: more arguments of run_stack.py."""
        road = workdir / "road.yaml"
        road.write_text("/**:\n  ros__parameters:\n    road:\n      lanes: 3\n      lane_width_m: 4.0\n"
                        "      lc_lateral_tol_m: 0.3\n")
        self.out = workdir / "stack"
        self.stdout = open(workdir / "run_stack.out", "w+")
        self.procs["run_stack"] = subprocess.Popen(
            [sys.executable, str(REPO / "bringup" / "run_stack.py"), "--road", str(road), "--record", str(self.out),
             *overrides.get("run_stack", [])],
            env=self.env, stdout=self.stdout, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
            start_new_session=True)

    def close(self):
        shutdown_ros(self.node, self.rclpy, self._saved)     # os.environ back too (it leaked ROS_DOMAIN_ID here)
        p = self.procs["run_stack"]
        p.send_signal(signal.SIGINT)
        code = p.wait(timeout=60)
        if self._lock is not None:
            self._lock.close()
        self.stdout.seek(0)
        return code, self.stdout.read()

    def drive(self, seconds):
        """The driver: set speed 25 m/s behind an 18 m/s car; once the advice says left (level OK) for 0.5 s it
        signals left and steers to the centre of lane 1, then releases the indicator."""
        from diagnostic_msgs.msg import DiagnosticStatus
        from nav_msgs.msg import Odometry
        from rclpy.qos import QoSProfile
        from sensor_msgs.msg import Joy
        advice = {"level": None}

        def on_advice(m):
            side = {kv.key: kv.value for kv in m.values}.get("side")
            advice["level"] = bytes(m.level) == b"\x00" and side == "left"
        self.node.create_subscription(DiagnosticStatus, "/maneuver/advice", on_advice, QoSProfile(depth=10))
        x, y, psi, v = 0.0, 0.5 * LANE_W, 0.0, 18.0       # behind the 18 m/s car at 1.5 s
        others = [[1, 18.0 * 1.5 + 4.8, 0.5 * LANE_W, 18.0], [2, 150.0, 1.5 * LANE_W, 27.0]]   # id, x, y, v
        target, changing, t_ok = None, False, None
        log = {"t": [], "x": [], "y": [], "v": [], "a": [], "tgap": [], "lane_change": []}
        t_next = time.monotonic()
        for k in range(int(seconds / 0.05)):
            t = k * 0.05
            if advice["level"] and target is None and t > 12.0:
                t_ok = t if t_ok is None else t_ok
                if t - t_ok >= 0.5:
                    target, changing = 1.5 * LANE_W, True
            elif not advice["level"]:
                t_ok = None
            psi_d = 0.0 if target is None else max(-0.04, min(0.04, 0.08 * (target - y)))
            delta = math.atan(L_WB * 2.0 * (psi_d - psi) / max(v, 1.0))
            if changing and abs(y - target) < 0.15:
                changing = False
            od = Odometry(header=self.header(-0.01), child_frame_id="base_link")
            od.pose.pose.position.x, od.pose.pose.position.y = x, y
            od.pose.pose.orientation.z, od.pose.pose.orientation.w = math.sin(psi / 2), math.cos(psi / 2)
            od.twist.twist.linear.x = v
            od.twist.twist.angular.z = v * math.tan(delta) / L_WB
            self.pubs["/vehicle/odom"].publish(od)
            self.pubs["/driver/input"].publish(Joy(header=self.header(-0.01, "base_link"),
                                                   axes=[16.0 * delta, 25.0], buttons=[int(changing), 0]))
            self.rclpy.spin_once(self.node, timeout_sec=0.005)
            rows = [(i, ox, oy, ov, 0.0, 4.8, 1.8) for i, ox, oy, ov in others if abs(ox - x) < 150.0]
            self.pubs["/sensing/objects"].publish(sensing_cloud(self.header(), rows))
            f = self.force if self.force is not None else resistance_n(v)
            a = (f - resistance_n(v)) / MASS_T
            ahead = [ox - x - 4.8 for _, ox, oy, _ in others
                     if ox > x and abs(oy - y) < 0.5 * LANE_W + 0.9]        # in the lane(s) the body covers
            log["t"].append(t)
            log["x"].append(x)
            log["y"].append(y)
            log["v"].append(v)
            log["a"].append(a)
            log["tgap"].append(min(ahead) / v if ahead and v > 1 else math.inf)
            log["lane_change"].append(changing)
            for _ in range(5):
                a = (f - resistance_n(v)) / MASS_T
                x += v * math.cos(psi) * 0.01
                y += v * math.sin(psi) * 0.01
                psi += v * math.tan(delta) / L_WB * 0.01
                v = max(v + a * 0.01, 0.0)
                for o in others:
                    o[1] += o[3] * 0.01
            t_next += 0.05
            while time.monotonic() < t_next:
                self.rclpy.spin_once(self.node, timeout_sec=max(0.0, min(0.01, t_next - time.monotonic())))
        return {k: np.array(v) for k, v in log.items()}


@pytest.fixture(scope="module")
def bicycle_run(tmp_path_factory):
    stack = BicycleStack(tmp_path_factory.mktemp("bicycle"))
    try:
        stack.wait_ready(timeout_s=90.0)
        log = stack.drive(36.0)
        dead = stack.dead()
        states = list(stack.rec.states)
    finally:
        code, out = stack.close()
    return log, states, dead, code, out


def test_run_stack_says_what_it_waits_for_and_stops_cleanly(bicycle_run):
    log, states, dead, code, out = bicycle_run
    assert dead == {} and code == 0, out
    assert "waiting for /vehicle/odom (nav_msgs/msg/Odometry" in out and "publishing /control/cmd" in out
    assert "stopped cleanly (exit 0)" in out


def test_the_acceleration_the_ego_shows_stays_in_the_bounds(bicycle_run):
    a = bicycle_run[0]["a"][20:]          # after the first second (the observer learns the resistance)
    assert a.max() <= 2.94 + 0.05 and a.min() >= -3.5 - 0.05, (a.max(), a.min())


def test_the_following_gap_is_the_selected_one_on_this_plant(bicycle_run):
    """Before the change, behind the 18 m/s car: 1.5 s (issue 17: 1.43-1.45 s on a plant that applies F/m; here,
    run_stack --resistance-observer-s 0, this plant follows at 1.481-1.485 s; with it 1.500-1.505 s)."""
    log = bicycle_run[0]
    follow = (log["t"] > 8.0) & (log["t"] < 12.0)
    assert np.abs(log["tgap"][follow] - 1.5).max() < 0.01, log["tgap"][follow]


def test_the_lane_change_completes_and_lane_change_ends(bicycle_run):
    log, states = bicycle_run[0], bicycle_run[1]
    assert abs(log["y"][-1] - 1.5 * LANE_W) < 0.3 and log["lane_change"].any() and not log["lane_change"][-1]
    assert "LANE_CHANGE" in states and states[-1] in ("CRUISE", "FOLLOW", "APPROACH")
    assert np.nanmin(log["tgap"]) > 1.0


@pytest.mark.parametrize("args, words", [
    (["--road", "bringup/params/vehicle.yaml"], "road: missing"),
    (["--vehicle", "bringup/params/road.yaml"], "vehicle: missing"),
    (["--road", "{bad_road}"], "road: lanes: 0: must be in [1, 6]"),
    (["--road", "{not_yaml}"], "not UTF-8"),
    (["--params-dir", "{empty}"], "lc_perception.yaml: <file>: missing"),
    (["--record", "{full}"], "exists and is not an empty directory"),
    (["--tick-s", "0"], "--tick-s: 0.0: outside"),
])
def test_run_stack_refuses_bad_files_and_arguments_before_anything_starts(tmp_path, args, words):
    (tmp_path / "bad_road.yaml").write_text("/**:\n  ros__parameters:\n    road:\n      lanes: 0\n")
    (tmp_path / "not_yaml.yaml").write_bytes(b"\xff\xfe road")
    (tmp_path / "empty").mkdir()
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("x")
    args = [a.format(**{n: tmp_path / f for n, f in (("bad_road", "bad_road.yaml"), ("not_yaml", "not_yaml.yaml"),
                                                      ("empty", "empty"), ("full", "full"))}) for a in args]
    r = subprocess.run([sys.executable, str(REPO / "bringup" / "run_stack.py"), *args], capture_output=True,
                       text=True, timeout=60, cwd=REPO)
    assert r.returncode == 2 and words in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert r.stdout == ""                                  # nothing started, nothing written
