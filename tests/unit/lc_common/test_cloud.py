"""PointCloud2 object lists: round trip and refusal of malformed clouds."""
import numpy as np
import pytest
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

from lc_common.cloud import FLOAT32, CloudError, decode, dtype_of, encode
from lc_common.contract import SENSING_FIELDS, TRUTH_FIELDS


def _objects(n=3):
    a = np.zeros(n, dtype=dtype_of(SENSING_FIELDS))
    a["id"] = np.arange(1, n + 1)
    a["x"], a["y"], a["vx"] = [10.0, 20.0, 30.0][:n], [1.85, 5.55, 1.85][:n], [20.0, 25.0, 15.0][:n]
    a["length"], a["width"] = 4.8, 1.8
    return a


def test_round_trip_preserves_every_field():
    a = _objects()
    msg = encode(PointCloud2, PointField, Header(frame_id="map"), a)
    assert msg.width == 3 and msg.point_step == 52  # uint32 + 6 float64
    b = decode(msg, SENSING_FIELDS)
    for name in a.dtype.names:
        np.testing.assert_array_equal(a[name], b[name])


def test_decode_subset_and_empty():
    truth = np.zeros(2, dtype=dtype_of(TRUTH_FIELDS))
    truth["lane"] = [0, 1]
    msg = encode(PointCloud2, PointField, Header(), truth)
    assert list(decode(msg, SENSING_FIELDS)["id"]) == [0, 0]
    empty = encode(PointCloud2, PointField, Header(), np.zeros(0, dtype=dtype_of(SENSING_FIELDS)))
    assert decode(empty, SENSING_FIELDS).size == 0


def test_missing_field_wrong_type_and_nan_are_refused():
    msg = encode(PointCloud2, PointField, Header(), _objects())
    msg.fields = [f for f in msg.fields if f.name != "vx"]
    with pytest.raises(CloudError, match="'vx' is missing"):
        decode(msg, SENSING_FIELDS)
    msg = encode(PointCloud2, PointField, Header(), _objects())
    msg.fields[1].datatype = FLOAT32
    with pytest.raises(CloudError, match="'x' has datatype 7"):
        decode(msg, SENSING_FIELDS)
    a = _objects()
    a["y"][1] = np.nan
    with pytest.raises(CloudError, match="non-finite"):
        decode(encode(PointCloud2, PointField, Header(), a), SENSING_FIELDS)
    msg = encode(PointCloud2, PointField, Header(), _objects())
    msg.data = msg.data[:-10]
    with pytest.raises(CloudError, match="bytes"):
        decode(msg, SENSING_FIELDS)
