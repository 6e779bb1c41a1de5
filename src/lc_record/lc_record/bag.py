"""rosbag2 directories with one MCAP file: writing (recorder) and reading (summary, report).

The MCAP uses profile ``ros2``, ``cdr`` message encoding and full ``ros2msg``
schemas (the message definition followed by every nested definition, as
rosbag2 writes them), so ``ros2 bag info``, Foxglove and the ``rosbags`` library
read it.  ``metadata.yaml`` (rosbag2 version 9) is written when the bag closes.
"""
from __future__ import annotations

import importlib
import json
import re
import struct
import sys
from pathlib import Path

import yaml
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
              "uint32", "int64", "uint64", "string", "wstring"}
_SEP = "=" * 80


def share_dir() -> Path:
    """Where the pip-installed ROS packages keep their interface files."""
    return Path(sys.prefix) / "share"


class UnknownType(ValueError):
    """A bag's schema name that is not a message type installed here."""


def msg_class(type_name: str):
    """'sensor_msgs/msg/PointCloud2' -> the Python message class; UnknownType for a name that is not
    ``pkg/msg/Name`` or a type whose interface is not installed (only installed ROS interfaces are imported)."""
    parts = type_name.split("/")
    if len(parts) != 3 or parts[1] != "msg" or not all(p.isidentifier() for p in parts):
        raise UnknownType(f"'{type_name}' is not a ROS message type name (pkg/msg/Name)")
    pkg, _, name = parts
    if not (share_dir() / pkg / "msg" / f"{name}.msg").is_file():
        raise UnknownType(f"unknown message type '{type_name}' (not installed here)")
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except (ImportError, AttributeError):
        raise UnknownType(f"message type '{type_name}' cannot be imported") from None


def _msg_text(pkg: str, name: str) -> str:
    return (share_dir() / pkg / "msg" / f"{name}.msg").read_text(encoding="utf-8")


def stamped_first(type_name: str) -> bool:
    """True if the message's first field is a Header or a Time (stamp readable from the CDR)."""
    if type_name.count("/") != 2:
        return False
    pkg, _, name = type_name.split("/")
    try:
        text = (share_dir() / pkg / "msg" / f"{name}.msg").read_text(encoding="utf-8")
    except OSError:
        return False
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line and "=" not in line:
            return line.split()[0] in ("std_msgs/Header", "Header", "builtin_interfaces/Time")
    return False


def _deps(pkg: str, text: str) -> list[tuple[str, str]]:
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        ftype = tokens[0]
        if len(tokens) > 1 and "=" in line:
            continue  # a constant such as "uint8 INT8 = 1"
        base = re.sub(r"\[.*\]$", "", ftype)
        base = re.sub(r"<=\d+$", "", base)
        if base in PRIMITIVES:
            continue
        if "/" in base:
            parts = base.split("/")
            out.append((parts[0], parts[-1]))
        else:
            out.append((pkg, base))
    return out


def full_definition(type_name: str) -> str:
    """The ros2msg schema text: the definition and all nested ones, depth first, each once."""
    pkg, _, name = type_name.split("/")
    main = _msg_text(pkg, name)
    seen, parts, stack = {(pkg, name)}, [], list(reversed(_deps(pkg, main)))
    while stack:
        dep = stack.pop()
        if dep in seen:
            continue
        seen.add(dep)
        text = _msg_text(*dep)
        parts.append(f"{_SEP}\nMSG: {dep[0]}/{dep[1]}\n{text}")
        stack.extend(reversed(_deps(dep[0], text)))
    return "\n".join([main.rstrip("\n")] + [p.rstrip("\n") for p in parts]) + "\n"


def type_hash(type_name: str) -> str:
    pkg, _, name = type_name.split("/")
    try:
        info = json.loads((share_dir() / pkg / "msg" / f"{name}.json").read_text(encoding="utf-8"))
        for h in info["type_hashes"]:
            if h["type_name"] == type_name:
                return h["hash_string"]
    except (OSError, KeyError, ValueError):
        pass
    return ""


def qos_dict(transient_local: bool, depth: int) -> dict:
    """An offered QoS profile in rosbag2 metadata version 9 form."""
    inf = {"sec": 9223372036, "nsec": 854775807}
    return {"history": "keep_last", "depth": depth, "reliability": "reliable",
            "durability": "transient_local" if transient_local else "volatile",
            "deadline": inf, "lifespan": inf, "liveliness": "automatic",
            "liveliness_lease_duration": inf, "avoid_ros_namespace_conventions": False}


class BagWriter:
    """One rosbag2 directory: ``<dir>/metadata.yaml`` and ``<dir>/<name>_0.mcap``."""

    def __init__(self, directory: str):
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=False)
        self.file_name = f"{self.dir.name}_0.mcap"
        self._fh = open(self.dir / self.file_name, "wb")
        self._w = Writer(self._fh, compression=CompressionType.ZSTD, chunk_size=1 << 20)
        self._w.start(profile="ros2", library="lc_highway recorder")
        self.topics: dict[str, dict] = {}
        self.t_min: int | None = None
        self.t_max = 0
        self.closed = False

    def add_topic(self, name: str, type_name: str, transient_local: bool = False) -> None:
        if name in self.topics:
            return
        schema = self._w.register_schema(name=type_name, encoding="ros2msg",
                                         data=full_definition(type_name).encode())
        qos = [qos_dict(transient_local, 1000)]
        # rosbag2's MCAP plugin keeps the offered QoS and the type hash on the channel too;
        # readers (rosbags) match channels to metadata.yaml topics on them
        ch = self._w.register_channel(topic=name, message_encoding="cdr", schema_id=schema, metadata={
            "offered_qos_profiles": yaml.safe_dump(qos, sort_keys=False), "topic_type_hash": type_hash(type_name)})
        self.topics[name] = {"type": type_name, "channel": ch, "count": 0, "qos": qos}

    def write(self, name: str, log_time_ns: int, data: bytes) -> None:
        t = self.topics[name]
        self._w.add_message(channel_id=t["channel"], log_time=log_time_ns, publish_time=log_time_ns,
                            data=data, sequence=t["count"])
        t["count"] += 1
        self.t_min = log_time_ns if self.t_min is None else min(self.t_min, log_time_ns)
        self.t_max = max(self.t_max, log_time_ns)

    def counts(self) -> dict[str, int]:
        return {k: v["count"] for k, v in self.topics.items()}

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        self._w.finish()
        self._fh.close()
        start = self.t_min or 0
        duration = max(0, self.t_max - start)
        total = sum(t["count"] for t in self.topics.values())
        meta = {"rosbag2_bagfile_information": {
            "version": 9,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": total,
            "topics_with_message_count": [
                {"topic_metadata": {"name": name, "type": t["type"], "serialization_format": "cdr",
                                    "offered_qos_profiles": t["qos"],
                                    "type_description_hash": type_hash(t["type"])},
                 "message_count": t["count"]}
                for name, t in sorted(self.topics.items())],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.file_name],
            "files": [{"path": self.file_name, "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": duration}, "message_count": total}],
            "custom_data": None,
            "ros_distro": "jazzy",
        }}
        (self.dir / "metadata.yaml").write_text(yaml.safe_dump(meta, sort_keys=False), encoding="utf-8")


def mcap_file(path: Path) -> Path:
    """The MCAP file of a bag directory (or the path itself)."""
    if path.is_dir():
        files = sorted(path.glob("*.mcap"))
        if not files:
            raise FileNotFoundError(f"{path}: no .mcap file in the directory")
        return files[0]
    return path


def salvage(directory: Path) -> dict:
    """A bag whose recorder died: its MCAP has no summary and there is no metadata.yaml, so no reader opens
    it.  What the file holds up to its last complete chunk is rewritten as a complete bag in the same
    directory; the damaged file is kept beside it (``*.mcap.damaged``).  Returns what was saved."""
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader
    directory = Path(directory)
    path = mcap_file(directory)
    damaged = path.with_name(path.name + ".damaged")
    path.rename(damaged)
    (directory / "metadata.yaml").unlink(missing_ok=True)
    work = directory.parent / f".{directory.name}.salvage" / directory.name
    w = BagWriter(str(work))
    n, last, stopped = 0, None, "end of file"
    try:
        with open(damaged, "rb") as fh:
            for schema, channel, message in NonSeekingReader(fh).iter_messages(log_time_order=False):
                if schema is None:
                    continue
                w.add_topic(channel.topic, schema.name,
                            "transient_local" in channel.metadata.get("offered_qos_profiles", ""))
                w.write(channel.topic, message.log_time, message.data)
                n, last = n + 1, max(last or 0, message.log_time)
    except (McapError, EOFError, ValueError, struct.error) as exc:   # the truncated end of the file
        stopped = f"{type(exc).__name__} {exc}".strip()
    w.close()
    for f in work.iterdir():
        f.rename(directory / f.name)
    work.rmdir()
    work.parent.rmdir()
    return {"messages": n, "last_log_time_s": None if last is None else last * 1e-9, "stopped_at": stopped,
            "damaged_file": damaged.name}


def read_bag(directory: str, topics: set[str] | None = None):
    """Yield (topic, log_time_ns, message) from a bag directory (or an .mcap path)."""
    from rclpy.serialization import deserialize_message
    path = Path(directory)
    files = sorted(path.glob("*.mcap")) if path.is_dir() else [path]
    classes: dict[str, type] = {}
    for f in files:
        with open(f, "rb") as fh:
            reader = make_reader(fh)
            for schema, channel, message in reader.iter_messages(topics=list(topics) if topics else None):
                cls = classes.get(schema.name)
                if cls is None:
                    cls = classes[schema.name] = msg_class(schema.name)
                yield channel.topic, message.log_time, deserialize_message(message.data, cls)
