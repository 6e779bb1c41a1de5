"""The driver model's indicator (``signal: always | never | late``) and its lane-keeping wander (issue 31)."""
import numpy as np
import pytest

from lc_common.vehicle import VehicleParams
from lc_sim import scenario as scn
from lc_sim.world import World


def drive(driver: dict, duration_s: float = 12.0, seed: int = 3):
    doc = {"name": "d", "duration_s": duration_s, "road": {"lanes": 2, "lane_width_m": 3.7},
           "ego": {"lane": 0, "v_mps": 25.0, "set_speed_mps": 25.0}, "driver": driver}
    w = World(scn.parse(doc, "d"), VehicleParams(), "point_mass", seed)
    p = w.p
    log = []
    while not w.done:
        w.step(p.damping_n_s_per_m * w.s[3] / p.transmission_c)      # hold the speed (eq. 2.1.1)
        log.append((w.t, w.s[1], w.drv.left, w.drv.right, w.drv.front_wheel_rad))
    return np.array(log, dtype=float)


CHANGE = {"lane_change": "at_time", "at_s": 2.0, "direction": "left", "duration_s": 5.0, "signal_s": 0.5}


def first(log, col):
    k = np.flatnonzero(log[:, col] > 0.5)
    return log[k[0], 0] if k.size else None


def test_always_signals_before_steering_never_steers_without_and_late_signals_after():
    for mode, indicator_at, steer_at in (("always", 2.0, 2.5), ("never", None, 2.0), ("late", 3.0, 2.0)):
        log = drive(dict(CHANGE, signal=mode, signal_late_s=1.0))
        moved = log[np.flatnonzero(np.abs(log[:, 4]) > 1e-9)[0], 0]      # the first steering
        assert moved == pytest.approx(steer_at, abs=0.06), mode
        on = first(log, 2)
        assert (on is None) if indicator_at is None else on == pytest.approx(indicator_at, abs=0.02), mode
        assert log[-1, 1] == pytest.approx(5.55, abs=0.1), mode        # the change is made all the same
        assert not log[:, 3].any()                                    # never right


def test_the_wander_is_slow_bounded_and_seeded():
    quiet = drive({"lane_change": "never"}, 120.0)
    assert np.abs(quiet[:, 1] - 1.85).max() < 1e-6
    a, b, c = (drive({"lane_change": "never", "wander_m": 0.3}, 120.0, seed) for seed in (3, 3, 4))
    off = a[:, 1] - 1.85
    assert 0.1 < np.abs(off).max() <= 0.3 + 0.02                     # within its size (the tracking lag aside)
    vy = np.gradient(a[:, 1], a[:, 0])
    assert np.abs(vy).max() < 0.1                                     # a drift, not a lane change
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert not a[:, 2:4].any()                                        # no indicator
