"""Object lists as sensor_msgs/PointCloud2, encoded and decoded with numpy.

The topic contract (lc_common.contract: the layouts) carries object-level data in
PointCloud2 messages: one "point" per object, named fields of fixed types.
Decoding checks the geometry (row_step = point_step x width, the data exactly
row_step x height bytes), that every required field exists with the required
datatype inside the point, and that the float fields are finite, so a malformed message is refused as a
whole with a reason instead of leaking garbage into a controller.
"""
from __future__ import annotations

import numpy as np

# sensor_msgs/PointField datatypes
INT8, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 = range(1, 9)
_NP = {INT8: "i1", UINT8: "u1", INT16: "<i2", UINT16: "<u2", INT32: "<i4",
       UINT32: "<u4", FLOAT32: "<f4", FLOAT64: "<f8"}
_DT = {np.dtype(v): k for k, v in _NP.items()}


class CloudError(ValueError):
    """A PointCloud2 does not carry the fields the contract requires."""


def dtype_of(fields) -> np.dtype:
    """Packed numpy dtype of a field layout ``((name, datatype), ...)``."""
    return np.dtype([(name, _NP[dt]) for name, dt in fields])


def encode(msg_cls, field_cls, header, array: np.ndarray):
    """A PointCloud2 (unordered, height 1) holding ``array`` (a structured array)."""
    msg = msg_cls()
    msg.header = header
    msg.height = 1
    msg.width = int(array.shape[0])
    offset = 0
    fields = []
    for name in array.dtype.names:
        sub = array.dtype.fields[name][0]
        f = field_cls()
        f.name, f.offset, f.datatype, f.count = name, offset, _DT[np.dtype(sub.str)], 1
        fields.append(f)
        offset += sub.itemsize
    msg.fields = fields
    msg.is_bigendian = False
    msg.point_step = array.dtype.itemsize
    msg.row_step = msg.point_step * msg.width
    msg.data = np.ascontiguousarray(array).tobytes()
    msg.is_dense = True
    return msg


def decode(msg, required) -> np.ndarray:
    """Structured array of the ``required`` fields of ``msg``; CloudError if malformed."""
    if msg.is_bigendian:
        raise CloudError("big-endian clouds are not supported")
    have = {f.name: f for f in msg.fields}
    names, formats, offsets = [], [], []
    for name, dt in required:
        f = have.get(name)
        if f is None:
            raise CloudError(f"field '{name}' is missing")
        if f.datatype != dt:
            raise CloudError(f"field '{name}' has datatype {f.datatype}, expected {dt}")
        if f.offset + np.dtype(_NP[dt]).itemsize > msg.point_step:
            raise CloudError(f"field '{name}' lies outside point_step {msg.point_step}")
        names.append(name)
        formats.append(_NP[dt])
        offsets.append(f.offset)
    n = int(msg.width) * int(msg.height)
    if msg.row_step != msg.point_step * msg.width:
        raise CloudError(f"row_step {msg.row_step} is not point_step {msg.point_step} x width {msg.width}")
    if len(msg.data) != msg.row_step * msg.height:
        raise CloudError(f"data holds {len(msg.data)} bytes, row_step x height is {msg.row_step * msg.height}")
    view = np.dtype({"names": names, "formats": formats, "offsets": offsets,
                     "itemsize": msg.point_step})
    raw = np.frombuffer(bytes(msg.data[: n * msg.point_step]), dtype=view, count=n)
    out = np.empty(n, dtype=dtype_of(required))
    for name in names:
        out[name] = raw[name]
    check_finite(out)
    return out


def check_finite(out: np.ndarray) -> None:
    """CloudError naming the first float field (in layout order) that holds a NaN or an infinity."""
    for name in out.dtype.names:
        if out[name].dtype.kind == "f" and not np.all(np.isfinite(out[name])):
            raise CloudError(f"field '{name}' holds a non-finite value")
