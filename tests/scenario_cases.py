"""A small valid scenario document and its variations (the scenario tests of both layers)."""
import copy

GOOD = {
    "name": "t", "duration_s": 10.0,
    "road": {"lanes": 2, "lane_width_m": 3.7},
    "ego": {"lane": 0, "x_m": 0.0, "v_mps": 20.0, "set_speed_mps": 25.0},
    "vehicles": [{"lane": 0, "x_m": 50.0, "v_mps": 18.0}],
    "driver": {"lane_change": "never"},
}


def _with(path, value):
    doc = copy.deepcopy(GOOD)
    node = doc
    keys = path.split(".")
    for k in keys[:-1]:
        node = node[int(k)] if k.isdigit() else node[k]
    last = keys[-1]
    if value is KeyError:
        del node[last]
    else:
        node[last] = value
    return doc
