"""lc_record.compare, the field-by-field check behind replay_bag --through."""
import math

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header, String

from lc_record.compare import compare_stream, flatten, format_table
from lc_common.cloud import dtype_of, encode
from lc_common.contract import SENSING_FIELDS


def _cloud(xs):
    arr = np.zeros(len(xs), dtype=dtype_of(SENSING_FIELDS))
    arr["id"] = np.arange(len(xs))
    arr["x"] = xs
    arr["vx"] = 20.0
    return encode(PointCloud2, PointField, Header(stamp=Time(sec=1), frame_id="map"), arr)


def _wrench(fx, sec=0):
    m = WrenchStamped()
    m.header.stamp.sec = sec
    m.wrench.force.x = fx
    return m


def test_a_cloud_is_compared_per_field_not_as_bytes():
    flat = flatten(_cloud([10.0, 42.5]))
    np.testing.assert_array_equal(flat["data.x"], [10.0, 42.5])
    np.testing.assert_array_equal(flat["data.id"], [0.0, 1.0])
    assert flat["header.frame_id"] == "map" and flat["header.stamp.sec"][0] == 1
    res = compare_stream("/o", [(0, _cloud([10.0, 42.5]))], [(0, _cloud([10.0, 42.6]))])
    assert res.n_different == 1 and "data.x[1]" in res.first and "42.5 -> 42.6" in res.first
    assert math.isclose(res.max_abs, 0.1, rel_tol=1e-9)


def test_numbers_within_the_tolerance_are_equal_and_beyond_it_differ():
    rec = [(i, _wrench(1000.0 + i, i)) for i in range(5)]
    near = [(i, _wrench(1000.0 + i + 5e-4, i)) for i in range(5)]
    assert compare_stream("/c", rec, near, atol=1e-3, rtol=0.0).equal
    assert compare_stream("/c", rec, near, atol=0.0, rtol=1e-6).equal        # 5e-4 < 1e-6 x 1000
    res = compare_stream("/c", rec, near, atol=1e-4, rtol=0.0)
    assert res.n_different == 5 and res.first.startswith("message 0 (t = 0.000 s): wrench.force.x")


def test_a_missing_message_is_a_difference_and_equal_infinities_are_not():
    inf = [(0, _wrench(math.inf))]
    assert compare_stream("/c", inf, [(0, _wrench(math.inf))]).equal
    assert not compare_stream("/c", inf, [(0, _wrench(-math.inf))]).equal
    short = compare_stream("/c", inf * 3, inf * 2)
    assert not short.equal and short.first == "3 messages recorded, 2 new"


def test_diagnostic_values_compare_as_numbers_where_they_are_numbers():
    def st(v, state):
        return DiagnosticStatus(name="advice", values=[KeyValue(key="v_ef", value=v), KeyValue(key="s", value=state)])
    assert compare_stream("/a", [(0, st("25.0", "S2"))], [(0, st("25.0000001", "S2"))]).equal
    res = compare_stream("/a", [(0, st("25.0", "S2"))], [(0, st("25.0", "S3"))])
    assert res.n_different == 1 and "'S2' -> 'S3'" in res.first


def test_state_sequences_are_run_length_collapsed_and_shown_when_they_differ():
    rec = [(i, String(data=s)) for i, s in enumerate(["CRUISE", "CRUISE", "FOLLOW", "FOLLOW", "LANE_CHANGE"])]
    new = [(i, String(data=s)) for i, s in enumerate(["CRUISE", "CRUISE", "CRUISE", "FOLLOW", "FOLLOW"])]
    res = compare_stream("/acc/state", rec, new)
    assert res.changes_recorded == ["CRUISE", "FOLLOW", "LANE_CHANGE"] and res.changes_new == ["CRUISE", "FOLLOW"]
    table = format_table([res])
    assert "DIFFERENT" in table and "CRUISE -> FOLLOW -> LANE_CHANGE" in table


def test_serialized_streams_skip_identical_bytes_and_decode_the_rest():
    from rclpy.serialization import deserialize_message, serialize_message
    decoded = []

    def dec(data):
        decoded.append(data)
        return deserialize_message(data, WrenchStamped)
    rec = [(i, serialize_message(_wrench(float(i), i))) for i in range(4)]
    new = rec[:3] + [(3, serialize_message(_wrench(3.5, 3)))]
    res = compare_stream("/c", rec, new, decode=dec)
    # the differing pair, and the first message once to see whether the topic carries states
    assert res.n_different == 1 and res.first.startswith("message 3") and len(decoded) == 3
