"""docs/foxglove/lc_highway_layout.json: every panel is placed, every topic is one the graph
publishes, and every message path resolves to a field of that topic's message type."""
import json
import re

import pytest

from harness import REPO
from lc_run import topology as graph
from lc_record.bag import msg_class

LAYOUT = REPO / "docs" / "foxglove" / "lc_highway_layout.json"
TYPES = {  # the contract of docs/interfaces.md
    "/vehicle/odom": "nav_msgs/msg/Odometry", "/driver/input": "sensor_msgs/msg/Joy",
    "/control/cmd": "geometry_msgs/msg/WrenchStamped", "/mpc/cmd": "geometry_msgs/msg/WrenchStamped",
    "/mpc/reference": "geometry_msgs/msg/PointStamped", "/acc/state": "std_msgs/msg/String",
    "/maneuver/state": "std_msgs/msg/String", "/maneuver/advice": "diagnostic_msgs/msg/DiagnosticStatus",
    "/viz/scene": "visualization_msgs/msg/MarkerArray", "/planner/path": "nav_msgs/msg/Path",
    "/mpc/prediction": "nav_msgs/msg/Path", "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}


def _leaves(node):
    if isinstance(node, str):
        return [node]
    assert set(node) >= {"first", "second", "direction"} and 0 < node.get("splitPercentage", 50) < 100
    return _leaves(node["first"]) + _leaves(node["second"])


def _resolve(path: str):
    """'/topic.a.b[1].c' -> the Python type of that field (fails if a name does not exist)."""
    topic, _, fields = path.partition(".")
    msg = msg_class(TYPES[topic])()
    value = msg
    for part in fields.split("."):
        m = re.fullmatch(r"(\w+)(?:\[(\d+)\])?", part)
        assert m, f"{path}: cannot parse '{part}'"
        assert m.group(1) in value.get_fields_and_field_types(), f"{path}: no field '{m.group(1)}'"
        value = getattr(value, m.group(1))
        if m.group(2) is not None:
            value = 0.0    # an element of a numeric array (axes[1])
    return type(value)


@pytest.fixture(scope="module")
def layout():
    return json.loads(LAYOUT.read_text())


def test_every_panel_is_placed_once_and_every_placed_panel_is_configured(layout):
    leaves = _leaves(layout["layout"])
    assert sorted(leaves) == sorted(layout["configById"]) and len(set(leaves)) == len(leaves)


def test_every_topic_is_published_by_the_graph_with_the_documented_type(layout):
    published = set(graph.all_topics([graph.SIM, *graph.CONTROLLERS]))
    topics = set(layout["configById"]["3D!scene"]["topics"])
    for cfg in layout["configById"].values():
        topics |= {p["value"].split(".")[0] for p in cfg.get("paths", [])}
        for key in ("topicPath", "topicToRender"):
            if key in cfg:
                topics.add(cfg[key])
    assert topics <= published and topics <= set(TYPES)
    doc = (REPO / "docs" / "interfaces.md").read_text()
    for t in topics:
        assert f"`{t}` | {TYPES[t].replace('/msg/', '/')}" in doc, t


def test_plots_read_numbers_and_state_timelines_read_strings(layout):
    for pid, cfg in layout["configById"].items():
        for p in cfg.get("paths", []):
            kind = _resolve(p["value"])
            assert kind is (float if pid.startswith("Plot!") else str), (pid, p["value"], kind)
