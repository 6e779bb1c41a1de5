"""Compare two streams of ROS messages field by field: the check behind ``replay_bag --through``.

A message is flattened to ``{field path: value}``: numbers (and number arrays, and
KeyValue strings that parse as numbers) become float arrays compared within
``atol + rtol |recorded|``; every other string (states, frame ids, keys) must be equal.
A PointCloud2's byte payload is unpacked with its own field layout, so an object list
compares per field (``data.x``, ``data.vx``, ...) rather than as raw bytes.

Streams are compared in order, message i against message i; a count that differs is a
difference too.  ROS-free apart from the message objects themselves.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

_PF = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 8: "f8"}  # PointField datatypes


def _cloud(msg) -> dict[str, np.ndarray]:
    dt = np.dtype({"names": [f.name for f in msg.fields], "formats": [_PF[f.datatype] for f in msg.fields],
                   "offsets": [f.offset for f in msg.fields], "itemsize": msg.point_step or 1})
    arr = np.frombuffer(bytes(msg.data), dtype=dt, count=msg.width * msg.height)
    return {f"data.{n}": arr[n].astype(float) for n in arr.dtype.names}


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def flatten(msg, prefix: str = "", out: dict | None = None) -> dict:
    """``{path: np.ndarray | str}`` of one message (recursive over nested messages and lists)."""
    out = {} if out is None else out
    if hasattr(msg, "get_fields_and_field_types"):
        if type(msg).__name__ == "PointCloud2":
            out.update({prefix + k: v for k, v in _cloud(msg).items()})
            for name in ("header", "height", "width", "fields"):
                flatten(getattr(msg, name), f"{prefix}{name}.", out)
            return out
        if type(msg).__name__ == "KeyValue":       # diagnostics values: numeric where they are numbers
            num = _number(msg.value)
            out[f"{prefix}{msg.key}"] = np.array([num]) if num is not None else msg.value
            return out
        for name in msg.get_fields_and_field_types():
            flatten(getattr(msg, name), f"{prefix}{name}.", out)
        return out
    key = prefix.rstrip(".")
    if isinstance(msg, str):
        out[key] = msg
    elif isinstance(msg, (bytes, bytearray)):
        out[key] = np.frombuffer(bytes(msg), dtype=np.uint8).astype(float)
    elif isinstance(msg, (list, tuple)) and msg and hasattr(msg[0], "get_fields_and_field_types"):
        out[f"{key}.len"] = np.array([float(len(msg))])
        for i, m in enumerate(msg):
            flatten(m, f"{key}[{i}].", out)
    elif isinstance(msg, (list, tuple)) and msg and isinstance(msg[0], str):
        out[key] = "\x1f".join(msg)
    else:
        out[key] = np.atleast_1d(np.asarray(msg, dtype=float)) if not isinstance(msg, (list, tuple)) or msg \
            else np.zeros(0)
    return out


@dataclass
class TopicDiff:
    """How one topic's new stream compares to the recorded one."""
    topic: str
    n_recorded: int
    n_new: int
    n_different: int = 0
    max_abs: float = 0.0
    first: str = ""                       # the first difference, readable
    changes_recorded: list = field(default_factory=list)  # state sequences (run-length collapsed)
    changes_new: list = field(default_factory=list)

    @property
    def equal(self) -> bool:
        return self.n_recorded == self.n_new and self.n_different == 0


def diff_fields(a: dict, b: dict, atol: float, rtol: float) -> tuple[str | None, float]:
    """(first differing field described, or None; max absolute numeric difference)."""
    first, worst = None, 0.0
    for k in sorted(a.keys() | b.keys()):
        va, vb = a.get(k), b.get(k)
        if va is None or vb is None:
            first = first or f"{k}: {'missing' if vb is None else 'extra'} in the new output"
            continue
        if isinstance(va, str) or isinstance(vb, str):
            if va != vb:
                first = first or f"{k}: {va!r} -> {vb!r}"
            continue
        if va.shape != vb.shape:
            first = first or f"{k}: {va.size} values -> {vb.size}"
            continue
        if va.size == 0:
            continue
        with np.errstate(invalid="ignore"):      # inf - inf: equal infinities are equal values
            d = np.where(va == vb, 0.0, np.abs(va - vb))
        d = np.where(np.isnan(va) & np.isnan(vb), 0.0, d)
        d = np.where(np.isnan(d), np.inf, d)
        worst = max(worst, float(d.max()))
        bad = d > atol + rtol * np.abs(np.nan_to_num(va))
        if bad.any():
            i = int(np.argmax(bad))
            first = first or f"{k}[{i}]: {va[i]:.9g} -> {vb[i]:.9g}"
    return first, worst


def _collapse(seq: list[str]) -> list[str]:
    return [s for i, s in enumerate(seq) if i == 0 or s != seq[i - 1]]


def compare_stream(topic: str, recorded: list[tuple[int, object]], new: list[tuple[int, object]],
                   atol: float = 1e-6, rtol: float = 1e-6, decode=None) -> TopicDiff:
    """Compare ``[(t_ns, message), ...]`` streams of one topic in order.

    With ``decode`` the items are serialized messages: byte-identical pairs are equal
    without decoding (the common case, and 50x faster for a trajectory), the others are
    decoded and compared field by field."""
    dec = decode or (lambda m: m)
    res = TopicDiff(topic, len(recorded), len(new))
    for i, ((ta, ma), (tb, mb)) in enumerate(zip(recorded, new)):
        if decode is not None and ma == mb:
            continue
        first, worst = diff_fields(flatten(dec(ma)), flatten(dec(mb)), atol, rtol)
        res.max_abs = max(res.max_abs, worst)
        if first is not None:
            res.n_different += 1
            if not res.first:
                res.first = f"message {i} (t = {ta * 1e-9:.3f} s): {first}"
    if not res.first and res.n_recorded != res.n_new:
        res.first = f"{res.n_recorded} messages recorded, {res.n_new} new"
    if recorded and type(dec(recorded[0][1])).__name__ == "String":
        res.changes_recorded = _collapse([dec(m).data for _, m in recorded])
        res.changes_new = _collapse([dec(m).data for _, m in new])
    return res


def format_table(diffs: list[TopicDiff]) -> str:
    """The comparison as a plain-text table, one topic per line, then the state sequences."""
    lines = [f"{'topic':<22} {'recorded':>8} {'new':>8} {'differ':>7} {'max |d|':>10}  first difference"]
    for d in diffs:
        lines.append(f"{d.topic:<22} {d.n_recorded:>8} {d.n_new:>8} {d.n_different:>7} {d.max_abs:>10.3g}  "
                     f"{'-' if d.equal else d.first}")
    for d in diffs:
        if d.changes_recorded or d.changes_new:
            same = "equal" if d.changes_recorded == d.changes_new else "DIFFERENT"
            lines.append(f"{d.topic} states ({same}): {' -> '.join(d.changes_recorded)}")
            if same != "equal":
                lines.append(f"{'':>{len(d.topic)}} new: {' -> '.join(d.changes_new)}")
    return "\n".join(lines)
