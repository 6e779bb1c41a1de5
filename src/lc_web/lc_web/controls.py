"""The person's controls, ROS-free: what the page's keys or gamepad ask for, as the contract's driver input.

The page sends two kinds of JSON message over its WebSocket (lc_web.server):

* ``{"type": "state", "steer": -1|0|1, "axis": null|float}``: what is held now (``steer`` +1 = a left key,
  -1 = a right key; ``axis`` a wheel's or gamepad's steering axis in [-1, 1], left negative as the Gamepad API
  reports it).  Sent on every change and every 50 ms as a heartbeat.
* ``{"type": "press", "what": "speed_up"|"speed_down"|"ind_left"|"ind_right"|"gap"|"quit"}``: one press.

Each tick (``step``) the steering wheel angle moves towards what is held at ``steer_rate_radps``: to
+-``steer_max_rad`` while a steer key is held, back to the centre when none is (a self-centring wheel), so a
tap is a small correction and a held key a growing one; an axis sets the angle at once (axis x
``steer_max_rad``).  The set speed changes by ``set_speed_step_mps`` per press.  An indicator press toggles that
side (the other side goes off), like a latched stalk, and it cancels itself once the ego is in the lane it
pointed to and the wheel is back near the centre (as a stalk cancels when the wheel returns).  A time-gap
press is one tick of buttons[2] (lc_acc selects the next time gap on its rising edge).

When the page has sent nothing for ``stall_s`` (a closed tab, a stalled page, a lost connection) the input is
neutral: no steering, indicators off, no key held; the set speed stays (never a faster one).  ``step`` reports
it as a diagnostic.  Nothing here reads a clock: the node passes the wall time of each message and each tick.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass

from lc_common import contract as c
from lc_common.params import param
from lc_common.road import lane_index

PRESSES = ("speed_up", "speed_down", "ind_left", "ind_right", "gap", "quit")
PAGE_MESSAGE_MAX_CHARS = 4096
LIVE_MESSAGES = 3               # the one a page sends as its socket opens, then two heartbeats


@dataclass(frozen=True)
class WebParams:
    """lc_web's parameters (bringup/params/lc_web.yaml)."""
    port: int = param(8765, "", 0, 65535, "TCP port of the page, on 127.0.0.1 only; 0 takes a free one")
    tick_s: float = param(0.05, "s", 0.01, 1.0, "lc_sim's tick: one input and one scene frame per tick")
    steer_rate_radps: float = param(0.3, "rad/s", 0.05, 5.0,
                                    "steering wheel speed while a steer key is held, and back to the centre")
    steer_max_rad: float = param(0.5, "rad", 0.05, 8.0, "steering wheel angle of a held key or a full axis")
    axis_deadzone: float = param(0.05, "", 0.0, 0.5, "a gamepad axis within this of 0 is the centre")
    set_speed_step_mps: float = param(1.0, "m/s", 0.1, 10.0, "set speed change per press")
    set_speed_max_mps: float = param(40.0, "m/s", 1.0, 60.0, "the highest set speed the keys select")
    stall_s: float = param(c.PERSON_STALE_S, "s", 0.05, 1.0,
                           "the page silent this long: neutral input (no steering, indicators off)")
    cancel_wheel_rad: float = param(0.05, "rad", 0.0, 1.0,
                                    "the indicator cancels itself in its lane once the wheel is within this")
    wait_for_page: bool = param(True, doc="report ready (so lc_sim starts t = 0) only once a page is connected")


class BadPage(ValueError):
    """A page message the bridge refuses (the reason); nothing of it is used."""


@dataclass(frozen=True)
class PageState:
    steer: int                  # +1 a left key held, -1 a right key, 0 none
    axis: float | None          # a steering axis in [-1, 1] (left negative), None without a gamepad


def parse_page(text: str) -> PageState | str:
    """A page message: its held state, or the name of a press; BadPage with the reason."""
    if not isinstance(text, str) or len(text) > PAGE_MESSAGE_MAX_CHARS:
        raise BadPage(f"not a text message of at most {PAGE_MESSAGE_MAX_CHARS} characters")
    try:
        m = json.loads(text)
    except ValueError as exc:
        raise BadPage(f"not JSON ({exc})") from None
    if not isinstance(m, dict):
        raise BadPage("not a JSON object")
    kind = m.get("type")
    if kind == "press":
        what = m.get("what")
        if what not in PRESSES:
            raise BadPage(f"press {what!r}: not one of {', '.join(PRESSES)}")
        return what
    if kind != "state":
        raise BadPage(f"type {kind!r}: not 'state' or 'press'")
    steer, axis = m.get("steer", 0), m.get("axis")
    if isinstance(steer, bool) or steer not in (-1, 0, 1):
        raise BadPage(f"steer {steer!r}: not -1, 0 or 1")
    if axis is not None:
        if isinstance(axis, bool) or not isinstance(axis, (int, float)) or not math.isfinite(axis) \
                or not -1.0 <= axis <= 1.0:
            raise BadPage(f"axis {axis!r}: not a number in [-1, 1]")
        axis = float(axis)
    return PageState(int(steer), axis)


class Controls:
    """The person's driver input, tick by tick."""

    def __init__(self, p: WebParams, lane_width_m: float, lanes: int, set_speed_mps: float):
        self.p, self.w, self.lanes = p, lane_width_m, lanes
        self.wheel = 0.0
        self.set_speed = set_speed_mps
        self.indicator = 0              # +1 left, -1 right
        self.indicator_lane: int | None = None
        self.held = PageState(0, None)
        self.gap_pending = 0
        self.gap_out = False
        self.last_page_s = -math.inf
        self.heard = 0                  # page messages so far
        self.quit = False
        self.lane: int | None = None

    # -- the page ---------------------------------------------------------------------
    def page(self, msg: PageState | str, wall_s: float) -> None:
        """A message from the page (parsed by ``parse_page``) at wall time ``wall_s``."""
        self.last_page_s = wall_s
        self.heard += 1
        if isinstance(msg, PageState):
            self.held = msg
            if msg.axis is not None:
                self._axis(msg.axis)
            return
        p = self.p
        if msg == "speed_up":
            self.set_speed = min(self.set_speed + p.set_speed_step_mps, p.set_speed_max_mps)
        elif msg == "speed_down":
            self.set_speed = max(self.set_speed - p.set_speed_step_mps, 0.0)
        elif msg in ("ind_left", "ind_right"):
            side = 1 if msg == "ind_left" else -1
            self.indicator = 0 if self.indicator == side else side
            self.indicator_lane = self.lane
        elif msg == "gap":
            self.gap_pending += 1
        elif msg == "quit":
            self.quit = True

    def _axis(self, axis: float) -> None:
        a = 0.0 if abs(axis) < self.p.axis_deadzone else axis
        self.wheel = -a * self.p.steer_max_rad            # the Gamepad API's left is negative

    def stalled(self, wall_s: float) -> bool:
        return wall_s - self.last_page_s > self.p.stall_s

    def live(self, wall_s: float) -> bool:
        """The page's heartbeat is running: ``LIVE_MESSAGES`` messages heard, the last within ``stall_s``.  The run
        waits for it (lc_web reports ready only then), so t = 0 never starts on a page still loading."""
        return self.heard >= LIVE_MESSAGES and not self.stalled(wall_s)

    # -- the tick ---------------------------------------------------------------------
    def step(self, dt_s: float, wall_s: float, y_m: float) -> list[c.Diag]:
        """Advance one tick of ``dt_s`` with the ego at lateral position ``y_m``; the diagnostics."""
        p = self.p
        self.lane = lane_index(y_m, self.w, self.lanes)
        if self.stalled(wall_s):
            was = self.wheel != 0.0 or self.indicator != 0 or self.held != PageState(0, None)
            self.wheel, self.indicator, self.held, self.gap_pending = 0.0, 0, PageState(0, None), 0
            self.gap_out = False
            if math.isfinite(self.last_page_s) or was:
                return [c.Diag("page:stalled", f"nothing from the page for more than {p.stall_s:g} s: neutral "
                                               "input (no steering, indicators off)")]
            return []
        if self.held.axis is None:
            target = self.held.steer * p.steer_max_rad
            step = p.steer_rate_radps * dt_s
            self.wheel += min(max(target - self.wheel, -step), step)
        else:
            self._axis(self.held.axis)
        if (self.indicator and self.indicator_lane is not None and self.lane == self.indicator_lane + self.indicator
                and abs(self.wheel) <= p.cancel_wheel_rad):
            self.indicator, self.indicator_lane = 0, None            # in the new lane, the wheel back: cancelled
        if self.indicator and self.indicator_lane is None:
            self.indicator_lane = self.lane
        self.gap_out = not self.gap_out and self.gap_pending > 0   # one tick on, at least one off between presses
        if self.gap_out:
            self.gap_pending -= 1
        return []

    def driver_input(self, t_ns: int) -> c.DriverInput:
        """The input as it stands (the tick's, or right after a page message)."""
        return c.DriverInput(t_ns, self.wheel, self.set_speed, self.indicator > 0, self.indicator < 0, self.gap_out)
