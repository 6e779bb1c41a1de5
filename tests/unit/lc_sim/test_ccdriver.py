"""UN R157's careful driver (lc_sim.ccdriver, Annex 4 Appendix 3): its timing and braking against closed forms,
what it perceives as a cut-in, and an ego it drives (``ego: {controller: cc_driver}``)."""

import numpy as np
import pytest
import yaml

from lc_sim.ccdriver import CcDriver, stopping_distance_m

W = 3.7
DT = 0.01


def drive(v0: float, others_at, t_end: float = 12.0):
    """Integrate the careful driver's acceleration by hand (v += a dt, x += v dt)."""
    cc = CcDriver(W)
    t, x, v, a_log = 0.0, 0.0, v0, []
    while t < t_end and v > 0.0:
        a = cc.accel(t, DT, x, 1.85, v, 4.8, others_at(t))
        a_log.append((t, a))
        v = max(v + a * DT, 0.0)
        x += v * DT
        t += DT
    return cc, x, np.array(a_log)


def test_it_waits_perception_and_reaction_then_builds_up_to_0_774_g_at_12_65_mps3():
    wall = [(1, 200.0, 1.85, 0.0, 4.8)]                        # a stopped car in the ego's lane
    cc, x, a = drive(30.0, lambda t: wall)
    t_seen = cc.perceived[0][0]
    assert t_seen == pytest.approx((200.0 - 4.8 - 2.0 * 30.0) / 30.0, abs=0.02)   # TTC 2 s
    before = a[a[:, 0] < t_seen + 1.15 - 1e-9]
    assert np.all(before[:, 1] == 0.0)                         # 0.4 s perceiving + 0.75 s reacting
    braking = a[a[:, 0] >= t_seen + 1.15 - 1e-9][:, 1]
    assert braking[0] == pytest.approx(-12.65 * DT)
    assert np.all(np.diff(braking[:55]) == pytest.approx(-12.65 * DT))          # the jerk of the build-up
    assert braking.min() == pytest.approx(-0.774 * 9.81)


@pytest.mark.parametrize("v0", [10.0, 20.0, 30.0])
def test_the_distance_to_stand_still_is_the_closed_form(v0):
    cc = CcDriver(W)
    wall = [(1, 1e4, 1.85, 0.0, 4.8)]
    t, x, v = 0.0, 0.0, v0
    cc.perceived_t, x0 = 0.0, 0.0                              # perceive at t = 0 (the wall far away)
    cc.risk = lambda *a: 1                                     # the risk lasts until it stands
    while v > 0.0:
        a = cc.accel(t, DT, x, 1.85, v, 4.8, wall)
        v = max(v + a * DT, 0.0)
        x += v * DT
        t += DT
    assert x - x0 == pytest.approx(stopping_distance_m(v0), abs=v0 * DT + 0.05)


def test_what_it_perceives_as_a_cut_in():
    cc = CcDriver(W)
    # a car in the left lane 20 m ahead (TTC 1.5 s), 10 m/s slower: a risk only once its centre is 0.375 m off
    # its lane centre toward the ego
    centre = 5.55
    assert cc.risk(0.0, 1.85, 30.0, 4.8, [(1, 20.0, centre - 0.30, 20.0, 4.8)]) is None
    assert cc.risk(0.0, 1.85, 30.0, 4.8, [(1, 20.0, centre - 0.40, 20.0, 4.8)]) == 1
    assert cc.risk(0.0, 1.85, 30.0, 4.8, [(1, 30.0, centre - 0.40, 20.0, 4.8)]) is None     # TTC 2.5 s
    # off its centre the other way, or not closing, or too far in time: no risk
    assert cc.risk(0.0, 1.85, 30.0, 4.8, [(1, 20.0, centre + 0.6, 20.0, 4.8)]) is None
    assert cc.risk(0.0, 1.85, 30.0, 4.8, [(1, 30.0, 1.85, 31.0, 4.8)]) is None
    assert cc.risk(0.0, 1.85, 30.0, 4.8, [(1, 100.0, 1.85, 20.0, 4.8)]) is None      # TTC 9.5 s
    assert cc.risk(0.0, 1.85, 30.0, 4.8, [(1, -10.0, 1.85, 20.0, 4.8)]) is None      # behind


def test_an_ego_driven_by_the_careful_driver_brakes_for_a_cut_in_and_keeps_its_lane(scenario_file):
    from lc_run.headless import Engine
    doc = {"name": "cc_cut_in", "duration_s": 8.0, "profile": "regulation", "road": {"lanes": 2, "lane_width_m": W},
           "ego": {"lane": 0, "v_mps": 30.0, "set_speed_mps": 30.0, "controller": "cc_driver"},
           "vehicles": [{"lane": 1, "x_m": 30.0, "v_mps": 22.0, "to_lane": 0, "lane_change_at_s": 0.5,
                         "lateral": {"vy_mps": 1.0}}],
           "driver": {"lane_change": "on_advice"}}
    eng = Engine(str(scenario_file(doc)))
    eng.run()
    s = eng.series()
    ego, t = s["ego"], s["t"]
    assert np.allclose(ego["y"], 1.85, atol=1e-6)              # it never steers, whatever the driver block says
    t_seen = eng.world.cc.perceived[0][0]
    # the cutter's centre is 0.375 m off its lane centre from 0.5 + 0.375 / 1.0 s; the gap 25.2 - 8 t (closing at
    # 8 m/s) gives a TTC under 2 s from t = (25.2 - 16) / 8 = 1.15 s: perceived then
    assert t_seen == pytest.approx((30.0 - 4.8 - 16.0) / 8.0, abs=0.03)
    assert np.all(ego["ax"][(t > 0.2) & (t < t_seen + 1.15 - 0.05)] > -0.05)
    assert ego["ax"].min() < -7.0 and eng.world.collision is None


def test_the_takeover_is_the_systems_run_bit_for_bit_until_the_careful_driver_perceives_then_its_response():
    """``controller: cc_takeover`` (the sweep's 'preventable' judge): the system drives and the driver steers
    until the careful driver first perceives a risk; from then on its pedal: 1.15 s off the accelerator, then
    braking built up at 12.65 m/s^3.  cut_ins run 75's kind: the ego, speeding up to its set speed, closes at
    6.6 m/s on a slower car in the next lane that moves over when the ego is 5 m behind its rear.  The cutter
    strikes the ego's side at 7.22 s whoever is on the pedals: the careful driver perceives it at 6.6 s and is
    still reacting.  (Keeping its initial 22 m/s from the start, ``cc_driver``, it is not there yet, and avoids
    it: the other judge, tests/unit/lc_sweep.)"""
    from lc_sim import scenario as scn
    from lc_run.headless import Engine
    doc = {"name": "takeover", "duration_s": 8.0, "profile": "regulation", "road": {"lanes": 2, "lane_width_m": W},
           "ego": {"lane": 0, "v_mps": 22.0, "set_speed_mps": 24.0},
           "vehicles": [{"lane": 1, "x_m": 45.0, "v_mps": 17.0, "to_lane": 0, "lane_change_at_s": 6.0,
                         "lane_change_s": 2.4}],
           "driver": {"lane_change": "never"}}
    runs = {}
    for ctrl in ("stack", "cc_takeover"):
        d = yaml.safe_load(yaml.safe_dump(doc))
        d["ego"]["controller"] = ctrl
        eng = Engine(scn.parse(d, "takeover"))
        eng.run()
        runs[ctrl] = eng
    sys_s, cc_s = runs["stack"].series(), runs["cc_takeover"].series()
    (t_seen, vid), *_ = runs["cc_takeover"].world.cc.perceived
    assert vid == 1 and 6.0 < t_seen < 8.0
    t = cc_s["t"]
    n = int(np.searchsorted(t, t_seen))                         # the ticks before the perception
    for f in ("x", "y", "vx", "ax"):
        np.testing.assert_array_equal(cc_s["ego"][f][:n], sys_s["ego"][f][:n])
    assert sys_s["ego"]["ax"][:n].max() > 0.1                   # (the system was accelerating: not a trivial copy)
    after = (t > t_seen + 0.05) & (t < t_seen + 1.15 - 0.05)
    assert np.abs(cc_s["ego"]["ax"][after]).max() < 0.05         # then off the accelerator, whatever the system says
    assert sys_s["ego"]["ax"][after].min() < -1.0                # (where the system brakes)
    hit_sys, hit_cc = runs["stack"].world.collision, runs["cc_takeover"].world.collision
    assert hit_sys is not None and hit_cc is not None and hit_sys.t_s == hit_cc.t_s == pytest.approx(7.22, abs=0.02)


def test_the_new_keys_are_refused_where_they_make_no_sense():
    from lc_sim import scenario as scn
    base = {"name": "x", "duration_s": 5.0, "road": {"lanes": 2, "lane_width_m": W},
            "ego": {"lane": 0, "v_mps": 25.0, "set_speed_mps": 25.0},
            "vehicles": [{"lane": 1, "x_m": 30.0, "v_mps": 22.0, "to_lane": 0, "lateral": {"vy_mps": 1.0}}]}
    assert scn.parse(base, "x").vehicles[0].lateral_vy_mps == 1.0
    for change, key in ((lambda d: d["ego"].update(controller="robot"), "ego.controller"),
                        (lambda d: d["vehicles"][0].pop("to_lane"), "vehicles[0].lateral"),
                        (lambda d: d["vehicles"][0].update(lane_change_s=3.0), "vehicles[0].lateral"),
                        (lambda d: d["vehicles"][0]["lateral"].update(vy_mps=9.0), "vehicles[0].lateral.vy_mps")):
        doc = yaml.safe_load(yaml.safe_dump(base))
        change(doc)
        with pytest.raises(scn.ScenarioError) as err:
            scn.parse(doc, "x")
        assert err.value.key == key, (key, str(err.value))
