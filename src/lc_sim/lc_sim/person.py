"""A person's hands instead of the driver model (scenario ``driver: {lane_change: person}``, bringup/drive.py).

The person's input arrives on /driver/person (lc_web, from the page's keys or wheel) in the /driver/input
layout.  The plant is steered with the newest one: front wheel angle = steering wheel angle / steering ratio
(vehicle.yaml), held to a driver's reach (lc_sim.driver's MAX_FRONT_WHEEL_RAD); the set speed, indicators
and time-gap button go on to /driver/input as they came.  An input older than ``contract.PERSON_STALE_S``
(lc_web stopped, the page went quiet) is none: no steering, indicators off, the last set speed (never a
faster one); the tick reports it on /diagnostics (lc_sim.tick).  ROS-free: lc_sim's node hands it each
sample with the sim time it arrived at.
"""
from __future__ import annotations

import math

from lc_common import contract as c
from lc_common.vehicle import VehicleParams

from .driver import MAX_FRONT_WHEEL_RAD, DriverOutput


class PersonDriver:
    """The driver interface of lc_sim.driver.Driver (``update``, ``on_advice``) for a person."""

    def __init__(self, vehicle: VehicleParams, set_speed_mps: float, stale_s: float = c.PERSON_STALE_S):
        self.p, self.stale_s = vehicle, stale_s
        self.set_speed = set_speed_mps
        self.last: c.DriverInput | None = None
        self.t_last = -math.inf
        self.inputs = 0
        self.changes, self.aborted = 0, False      # what the world reads of a driver model

    def hands(self, t: float, inp: c.DriverInput) -> None:
        """The person's input ``inp`` arrived at sim time ``t``."""
        self.last, self.t_last = inp, t
        self.inputs += 1

    def stale(self, t: float) -> bool:
        """No input within ``stale_s`` before ``t`` (or none yet)."""
        return self.last is None or t - self.t_last > self.stale_s + 1e-9

    def on_advice(self, t: float, advised: bool, side: int, T_s: float = math.nan, abort: bool = False) -> None:
        """A person reads the advice on the page, not here."""

    def update(self, t: float, y: float, psi: float, v: float, vy_map: float) -> DriverOutput:
        if self.stale(t):
            return DriverOutput(0.0, 0.0, self.set_speed, False, False)
        d = self.last
        ratio = self.p.steering_ratio
        front = min(max(d.steer_wheel_rad / ratio, -MAX_FRONT_WHEEL_RAD), MAX_FRONT_WHEEL_RAD)
        self.set_speed = d.set_speed_mps
        return DriverOutput(front * ratio, front, d.set_speed_mps, d.left, d.right, d.gap_button)
