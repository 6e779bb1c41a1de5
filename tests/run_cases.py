"""A hand-built run (ground-truth series) shared by the lane-change metrics and the judges' tests."""
import numpy as np

W = 3.7


def series():
    """Ego at 25 m/s moves from lane 0 to lane 1 between 2 s and 6 s (y linear in t);
    vehicle 1 is 60 m ahead in lane 0 at 25 m/s, vehicle 2 in lane 1 starts 40 m behind at 28 m/s."""
    t = np.round(np.arange(0.0, 10.0 + 1e-9, 0.05), 10)
    y = np.interp(t, [0, 2, 6, 10], [1.85, 1.85, 5.55, 5.55])
    ego = np.zeros(len(t), dtype=[(k, "f8") for k in ("x", "y", "vx", "vy", "ax", "length", "width")] + [("lane", "i4")])
    ego["x"], ego["y"], ego["vx"], ego["vy"] = 25 * t, y, 25.0, np.gradient(y, t)
    ego["length"], ego["width"], ego["lane"] = 4.8, 1.8, np.floor(y / W)
    others = {1: {"x": 60 + 25 * t, "y": np.full_like(t, 1.85), "vx": np.full_like(t, 25.0),
                  "lane": np.zeros_like(t), "length": np.full_like(t, 4.8)},
              2: {"x": -40 + 28 * t, "y": np.full_like(t, 5.55), "vx": np.full_like(t, 28.0),
                  "lane": np.ones_like(t), "length": np.full_like(t, 4.8)}}
    return {"t": t, "ego": ego, "others": others}


TRANSITIONS = [{"t_s": 2.0, "event": "E4", "state": "LANE_CHANGE"}, {"t_s": 6.0, "event": "E14", "state": "CRUISE"}]
