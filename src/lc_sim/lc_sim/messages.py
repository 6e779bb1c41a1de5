"""The plant's state as the contract's samples, encoded (the node publishes them)."""
from __future__ import annotations

from lc_common import contract as c
from lc_common.wiring import EVERY, Outputs

from .models import PSI, R, V, VY, X, Y


def odometry(t_ns: int, s, how: Outputs = EVERY):
    """The ego state s (lc_sim.models' indices) as /vehicle/odom: pose in map, twist in base_link (or, in the
    headless engine, the sample its decode would give)."""
    return how.emit(c.ODOM, c.Odom(t_ns, float(s[X]), float(s[Y]), float(s[PSI]), float(s[V]), float(s[VY]),
                                   float(s[R])), c.encode_odom)


def driver_input(t_ns: int, d, how: Outputs = EVERY):
    """/driver/input: the driver model's steering wheel angle, set speed and indicators."""
    return how.emit(c.DRIVER, c.DriverInput(t_ns, float(d.steer_wheel_rad), float(d.set_speed_mps), bool(d.left),
                                            bool(d.right), bool(d.gap_button)), c.encode_driver)
