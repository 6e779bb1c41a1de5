"""lc_sim.faults: where dropped frames fall and when delayed odometry is due."""
import math

import numpy as np

from lc_sim.faults import FaultInjector, latency_stats
from lc_sim.scenario import FaultSpec


def test_drops_follow_the_probability_and_the_seed_only():
    inj = FaultInjector(FaultSpec(drop_objects_p=0.2), 3)
    pattern = [inj.drop_objects() for _ in range(10_000)]
    assert abs(np.mean(pattern) - 0.2) < 0.015 and inj.counts["objects_dropped"] == sum(pattern)
    again = FaultInjector(FaultSpec(drop_objects_p=0.2), 3)
    assert [again.drop_objects() for _ in range(10_000)] == pattern
    other = FaultInjector(FaultSpec(drop_objects_p=0.2), 4)
    assert [other.drop_objects() for _ in range(10_000)] != pattern
    assert not any(FaultInjector(FaultSpec(), 3).drop_objects() for _ in range(1000))


def test_delayed_items_come_out_when_due_in_order():
    inj = FaultInjector(FaultSpec(odom_delay_s=0.05), 0)
    assert inj.delay_odom("k0", 1.00) and inj.delay_odom("k1", 1.05)
    assert inj.next_due_s == 1.05
    assert inj.due(1.049) == [] and inj.due(1.05) == ["k0"]
    assert inj.due(2.0, everything=False) == ["k1"] and inj.next_due_s == math.inf
    inj.delay_odom("k2", 3.0)
    assert inj.due(0.0, everything=True) == ["k2"] and inj.counts["odom_delayed"] == 3
    assert not FaultInjector(FaultSpec(), 0).delay_odom("x", 0.0)


def test_latency_percentiles_in_milliseconds():
    st = latency_stats([i * 1e-3 for i in range(1, 101)])
    assert st["n"] == 100 and st["max"] == 100.0
    assert math.isclose(st["p50"], 50.5) and math.isclose(st["p99"], 99.01)
    assert latency_stats([]) == {"n": 0}
