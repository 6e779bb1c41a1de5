"""lc_web node: the bridge between a person at the page and the graph (bringup/drive.py).

Topics in (the contract's decoders, lc_web.scene.TOPICS): the tick's odometry, ground truth, driver input,
advice, ACC status, plan and lc_mpc's prediction -> one frame per tick to the page (lc_web.scene).  The page's
keys or gamepad (lc_web.controls) -> /driver/person, on every tick (stamped with it) and at once on every press;
lc_sim steers the plant with it and puts it on /driver/input.  A page message the bridge refuses, and a page
that goes quiet (neutral input after ``stall_s``), are reported on /diagnostics.  With ``wait_for_page`` the
node reports ready only once a page is connected, so t = 0 is when the person is there.  The page's quit
ends the node (exit 0); bringup/drive.py then ends the run.
"""
from __future__ import annotations

import sys
import threading
import time

from lc_common import contract as c
from lc_common.rosnode import LcNode, run

from .controls import BadPage, Controls, WebParams, parse_page
from .scene import TOPICS, Frames
from .server import PageServer

NAME = "lc_web"


class WebNode(LcNode):
    def __init__(self):
        super().__init__(NAME, WebParams)
        p = self.params
        self.load_shared(road=True)
        self.lock = threading.Lock()
        self.controls = Controls(p, self.road.lane_width_m, self.road.lanes, set_speed_mps=0.0)
        self.have_set_speed = False
        self.frames = Frames(self.road.lanes, self.road.lane_width_m, p.tick_s)
        self.pub = self.output(c.PERSON)
        for topic in TOPICS:
            self.listen(topic, c.decoder(topic), self._sample_cb(topic), topic.name.strip("/").replace("/", "_"),
                        required=topic in (c.ODOM, c.TRUTH))
        self.listen(c.SIM_RESULT, c.decode_sim_result, self._on_result, "sim_result")
        self.pages = 0
        self.server = PageServer(p.port, {"mode": "drive", "road": {"lanes": self.road.lanes,
                                                                    "lane_width_m": self.road.lane_width_m}},
                                 self._on_page, self._on_clients)
        self.url = self.server.start()
        print(f"lc_web: the page is at {self.url}", flush=True)

    # -- the graph --------------------------------------------------------------------
    def _sample_cb(self, topic: c.Topic):
        def cb(sample) -> None:
            with self.lock:
                self.frames.add(topic, sample)
                if topic is c.DRIVER and not self.have_set_speed:      # lc_sim's: the scenario's set speed
                    self.controls.set_speed, self.have_set_speed = sample.set_speed_mps, True
                if topic is c.ODOM:
                    self._tick(sample)
                elif topic is c.TRUTH:
                    frame = self.frames.frame()
                    if frame is not None:
                        frame["person"] = self._person()
                        self.server.broadcast({"type": "frame", **frame})
        return cb

    def _tick(self, odom: c.Odom) -> None:
        self.now_ns = odom.t_ns
        self.report(self.controls.step(self.params.tick_s, time.perf_counter(), odom.y_m))
        self._publish()

    def _publish(self) -> None:
        if self.have_set_speed:
            self.pub.publish(c.encode_driver(self.controls.driver_input(self.now_ns)))

    def _person(self) -> dict:
        k = self.controls
        return {"wheel_rad": round(k.wheel, 3), "set_kmh": round(k.set_speed * 3.6, 1), "indicator": k.indicator,
                "stalled": k.stalled(time.perf_counter()), "pages": self.pages}

    def _on_result(self, result: dict) -> None:
        self.server.broadcast({"type": "end", "result": result})

    # -- the page (the server's thread) -----------------------------------------------
    def _on_page(self, text: str, wall_s: float) -> None:
        with self.lock:
            try:
                msg = parse_page(text)
            except BadPage as exc:
                self.warn("bad_page", f"page message refused: {exc}")
                return
            quit_before = self.controls.quit
            self.controls.page(msg, wall_s)
            if isinstance(msg, str):
                self._publish()             # a press goes out now, not at the next tick
            if self.controls.quit and not quit_before:
                print("lc_web: the page quit", flush=True)
                self.request_stop()

    def _on_clients(self, n: int) -> None:
        with self.lock:
            self.pages = n

    def _check_ready(self) -> None:
        with self.lock:
            waiting = self.pages == 0 or not self.controls.live(time.perf_counter())
        if self.params.wait_for_page and waiting:
            return
        super()._check_ready()

    def destroy_node(self) -> None:
        self.server.stop()
        super().destroy_node()


def main() -> None:
    sys.exit(run(WebNode))


if __name__ == "__main__":
    main()
