"""The plant's state as ROS messages (the node publishes them)."""
from __future__ import annotations

import math

from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy
from std_msgs.msg import Header

from .models import PSI, R, V, VY, X, Y


def odometry(hdr: Header, s) -> Odometry:
    """The ego state s (lc_sim.models' indices) as nav_msgs/Odometry: pose in map, twist in base_link."""
    odom = Odometry(header=hdr, child_frame_id="base_link")
    odom.pose.pose.position.x, odom.pose.pose.position.y = float(s[X]), float(s[Y])
    odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(s[PSI] / 2), math.cos(s[PSI] / 2)
    odom.twist.twist.linear.x, odom.twist.twist.linear.y = float(s[V]), float(s[VY])
    odom.twist.twist.angular.z = float(s[R])
    return odom


def driver_input(stamp, d) -> Joy:
    """/driver/input (docs/interfaces.md): axes [steering wheel angle rad, set speed m/s],
    buttons [left indicator, right indicator]."""
    return Joy(header=Header(stamp=stamp, frame_id="base_link"),
               axes=[float(d.steer_wheel_rad), float(d.set_speed_mps)], buttons=[int(d.left), int(d.right)])
