"""/viz/scene: the road and the vehicles as visualization_msgs/MarkerArray for Foxglove."""
from __future__ import annotations

import math

import numpy as np
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from lc_common.contract import MAP

from .scenario import Scenario

EGO_RGBA = (0.1, 0.5, 1.0, 0.9)
TRAFFIC_RGBA = (0.9, 0.6, 0.1, 0.9)
ROAD_AHEAD_M, ROAD_BEHIND_M = 300.0, 100.0


def scene_markers(stamp, sc: Scenario, truth: np.ndarray, ego_psi: float) -> MarkerArray:
    """Lane lines around the ego (ego = row 0 of ``truth``) and one cube per vehicle."""
    hdr = Header(stamp=stamp, frame_id=MAP)
    ego_x = float(truth["x"][0])
    road = Marker(header=hdr, ns="road", id=0, type=Marker.LINE_LIST, action=Marker.ADD)
    road.scale.x = 0.15
    road.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=0.8)
    road.pose.orientation.w = 1.0
    x0, x1 = ego_x - ROAD_BEHIND_M, ego_x + ROAD_AHEAD_M
    for k in range(sc.lanes + 1):
        y = k * sc.lane_width_m
        road.points += [Point(x=x0, y=y), Point(x=x1, y=y)]
    markers = [road]
    for row in truth:
        m = Marker(header=hdr, ns="vehicles", id=int(row["id"]), type=Marker.CUBE, action=Marker.ADD)
        m.pose.position.x, m.pose.position.y, m.pose.position.z = float(row["x"]), float(row["y"]), 0.75
        yaw = ego_psi if row["id"] == 0 else 0.0
        m.pose.orientation.z, m.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        m.scale.x, m.scale.y, m.scale.z = float(row["length"]), float(row["width"]), 1.5
        r, g, b, a = EGO_RGBA if row["id"] == 0 else TRAFFIC_RGBA
        m.color = ColorRGBA(r=r, g=g, b=b, a=a)
        markers.append(m)
        label = Marker(header=hdr, ns="labels", id=int(row["id"]), type=Marker.TEXT_VIEW_FACING,
                       action=Marker.ADD, text=f"{int(row['id'])}: {row['vx']:.1f} m/s")
        label.pose.position.x, label.pose.position.y, label.pose.position.z = float(row["x"]), float(row["y"]), 2.5
        label.pose.orientation.w = 1.0
        label.scale.z = 1.0
        label.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
        markers.append(label)
    return MarkerArray(markers=markers)
