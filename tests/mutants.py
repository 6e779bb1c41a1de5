"""Hostile scenario files made from the shipped catalogue (issue 15, item 6): (label, bytes) pairs, each invalid
by construction (it breaks a rule of docs/scenarios.md).  The unit layer feeds them to the loader in process,
the graph layer to the command line."""
from __future__ import annotations

import copy

import yaml

from harness import REPO


SHIPPED = sorted((REPO / "bringup" / "scenarios").glob("*.yaml"))


def _leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, path + (i,))
    else:
        yield path, node


def _set(doc, path, value):
    doc = copy.deepcopy(doc)
    node = doc
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return doc


def _maps(node, path=()):
    if isinstance(node, dict):
        yield path
        for k, v in node.items():
            yield from _maps(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _maps(v, path + (i,))


def mutants():
    """(label, bytes of the file) for every shipped scenario: each number made 1e300, each string a number,
    each flag a string, an unknown key in every mapping, a required key removed; and text-level breakage."""
    out = []
    for f in SHIPPED:
        doc = yaml.safe_load(f.read_text())
        for path, v in _leaves(doc):
            if isinstance(v, bool):
                bad = "maybe"
            elif isinstance(v, (int, float)):
                bad = 1e300
            elif isinstance(v, str):
                bad = 12345
            else:
                continue
            out.append((f"{f.stem}:{'.'.join(map(str, path))}={bad}", yaml.safe_dump(_set(doc, path, bad)).encode()))
        for path in _maps(doc):
            m = copy.deepcopy(doc)
            node = m
            for k in path:
                node = node[k]
            node["no_such_key"] = 1
            out.append((f"{f.stem}:{'.'.join(map(str, path))}.no_such_key", yaml.safe_dump(m).encode()))
        for key in ("name", "duration_s", "road", "ego"):
            m = copy.deepcopy(doc)
            del m[key]
            out.append((f"{f.stem}:-{key}", yaml.safe_dump(m).encode()))
        text = f.read_bytes()
        out += [
            (f"{f.stem}:latin-1", text.replace(b"#", b"\xe9#", 1) if b"#" in text else b"\xff" + text),
            (f"{f.stem}:duplicate name", text + b"\nname: again\n"),
            (f"{f.stem}:traversal", yaml.safe_dump(_set(doc, ("name",), "../../etc/evil")).encode()),
            (f"{f.stem}:time gap not an option", yaml.safe_dump(_set(doc, ("ego", "time_gap_s"), 0.9)).encode()),
            (f"{f.stem}:dt does not divide the tick", yaml.safe_dump(_set(doc, ("dt_s",), 0.003)).encode()),
            (f"{f.stem}:unknown acc state", yaml.safe_dump(_set(doc, ("expect",), {"acc_states": ["CRUSE"]})).encode()),
            # issue 27: a complex key (a list as a key) used to end in a traceback
            (f"{f.stem}:complex key", text + b"\n? [a, b]\n: 1\n"),
            # ... and an expectation the road cannot meet ran the whole scenario before failing it
            (f"{f.stem}:final lane beyond the road",
             yaml.safe_dump(_set(doc, ("expect",), {"final_lane": doc["road"]["lanes"]})).encode()),
        ]
    bomb = b'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n' + b"".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [*{chr(97 + i)},*{chr(97 + i)},*{chr(97 + i)},*{chr(97 + i)},*{chr(97 + i)},"
        f"*{chr(97 + i)},*{chr(97 + i)},*{chr(97 + i)},*{chr(97 + i)}]\n".encode() for i in range(9))
    out += [
        ("billion laughs", bomb),
        ("deep nesting", b"name: deep\nroad: " + b"[" * 5000 + b"]" * 5000 + b"\n"),
        ("5000-digit integer", b"name: big\nduration_s: " + b"9" * 5000 + b"\n"),
        ("400-digit integer", b"name: big\nduration_s: " + b"9" * 400 + b"\n"),
        ("not a mapping", b"- just\n- a list\n"),
        ("empty", b""),
        ("binary", bytes(range(256)) * 4),
        ("too large", b"# " + b"x" * (300 * 1024) + b"\n"),
        ("tab soup", b"name:\t\t[\n"),
    ]
    return out


MUTANTS = mutants()
