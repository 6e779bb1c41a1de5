"""lc_record.rss: ad-rss on hand-made situations (issue 29): its safe distance against RSS's formula, and who
created a dangerous situation (Shalev-Shwartz et al. 2017, ../shared/standards.md)."""
import numpy as np
import pytest

from lc_record.rss import DEFAULT, HIGHWAY, RssJudge, judge_run

W = 3.7
DT = 0.05


def d_min(v_r, v_f, p_r, p_f):
    """RSS's safe longitudinal distance, rear car r behind front car f, same direction (by hand)."""
    rho, a = p_r.response_s, p_r.lon_accel_max
    return max(v_r * rho + 0.5 * a * rho ** 2 + (v_r + rho * a) ** 2 / (2 * p_r.lon_brake_min)
               - v_f ** 2 / (2 * p_f.lon_brake_max), 0.0)


def car(x, y, vx, vy=0.0, i=1):
    return {"id": i, "x": x, "y": y, "vx": vx, "vy": vy, "length": 4.8, "width": 1.8}


@pytest.mark.parametrize("params", [DEFAULT, HIGHWAY], ids=["default", "highway"])
@pytest.mark.parametrize("v_r,v_f", [(25.0, 25.0), (30.0, 20.0), (20.0, 28.0)])
def test_the_safe_distance_is_rss_formula_both_ways(params, v_r, v_f):
    j = RssJudge(2, W, params)
    j.tick(j.scene(car(0.0, 1.85, v_r, i=0), [car(60.0, 1.85, v_f)]))              # the ego behind
    lon_safe, lat_safe, dangerous, safe, current = j.rows[-1]["by"][1]
    assert safe == pytest.approx(d_min(v_r, v_f, params["ego"], params["other"]), rel=1e-3, abs=0.01)
    assert current == pytest.approx(60.0 - 4.8)
    assert lon_safe == (current > safe) and not lat_safe and dangerous == (not lon_safe)
    j.tick(j.scene(car(60.0, 1.85, v_f, i=0), [car(0.0, 1.85, v_r)]))              # the other behind: its dynamics
    safe = j.rows[-1]["by"][1][3]
    assert safe == pytest.approx(d_min(v_r, v_f, params["other"], params["ego"]), rel=1e-3, abs=0.01)


def test_the_documented_defaults_call_ordinary_following_unsafe_and_the_highway_set_does_not():
    for gap_s, default_ok, highway_ok in ((1.5, False, True), (2.0, False, True), (1.0, False, False)):
        for params, ok in ((DEFAULT, default_ok), (HIGHWAY, highway_ok)):
            j = RssJudge(2, W, params)
            j.tick(j.scene(car(0.0, 1.85, 25.0, i=0), [car(4.8 + 25.0 * gap_s, 1.85, 25.0)]))
            assert (not j.rows[-1]["by"][1][2]) == ok, (gap_s, params is DEFAULT)


def run(ego_y, ego_vx, ego_ax, o_x, o_y, o_vx, t_end=6.0):
    """A series of ground truth: the ego from x = 0 with the given y(t), speed and acceleration; one other."""
    t = np.round(np.arange(0.0, t_end + 1e-9, DT), 10)
    vx = np.broadcast_to(ego_vx(t), t.shape).astype(float)
    ego = {"x": np.concatenate([[0.0], np.cumsum(vx[:-1] * DT)]), "y": ego_y(t), "vx": vx,
           "ax": np.broadcast_to(ego_ax(t), t.shape).astype(float), "length": np.full_like(t, 4.8),
           "width": np.full_like(t, 1.8)}
    ego["vy"] = np.gradient(ego["y"], t)
    oy = o_y(t)
    other = {"x": o_x(t), "y": oy, "vx": np.full_like(t, o_vx), "vy": np.gradient(oy, t),
             "length": np.full_like(t, 4.8), "width": np.full_like(t, 1.8)}
    return {"t": t, "ego": ego, "others": {1: other}}


def lane_move(y0, y1, t0, dur):
    return lambda t: y0 + (y1 - y0) * np.clip((t - t0) / dur, 0.0, 1.0)


def only(episodes):
    assert len(episodes) == 1, episodes
    return episodes[0]


def test_a_car_cutting_in_5_m_ahead_is_not_the_egos_doing():
    s = run(lambda t: np.full_like(t, 1.85), lambda t: 25.0, lambda t: 0.0,
            lambda t: 4.8 + 5.0 + 22.0 * t, lane_move(5.55, 1.85, 1.0, 2.0), 22.0, t_end=2.5)
    e = only(judge_run(s, 2, W)["highway"]["episodes"])
    assert (e["created_by"], e["how"], e["vehicle"]) == ("other", "lateral", 1)


def test_the_ego_cutting_in_5_m_ahead_of_a_faster_car_is_its_doing():
    s = run(lane_move(1.85, 5.55, 1.0, 2.0), lambda t: 25.0, lambda t: 0.0,
            lambda t: -(4.8 + 5.0) + 28.0 * (t - 3.0) + 25.0 * 3.0, lambda t: np.full_like(t, 5.55), 28.0,
            t_end=3.0)
    e = only(judge_run(s, 2, W)["highway"]["episodes"])
    assert (e["created_by"], e["how"]) == ("ego", "lateral")


def test_closing_on_a_slow_car_without_braking_is_the_egos_and_not_proper_braking_at_b_min_is():
    slow = dict(o_x=lambda t: 80.0 + 20.0 * t, o_y=lambda t: np.full_like(t, 1.85), o_vx=20.0)
    s = run(lambda t: np.full_like(t, 1.85), lambda t: 30.0, lambda t: 0.0, t_end=4.0, **slow)
    e = only(judge_run(s, 2, W)["highway"]["episodes"])
    assert (e["created_by"], e["how"], e["ego_proper"]) == ("ego", "longitudinal", False)
    # the same approach, the ego braking at 6.5 m/s^2 (over b_min) one response time (0.5 s) after the danger
    k0 = int(round(e["start_s"] / DT)) + 10
    v = np.full(81, 30.0)
    for k in range(k0 + 1, 81):
        v[k] = max(v[k - 1] - 6.5 * DT, 20.0)
    ax = np.where(np.arange(81) >= k0, -6.5, 0.0)
    s = run(lambda t: np.full_like(t, 1.85), lambda t: v, lambda t: ax, t_end=4.0, **slow)
    e = judge_run(s, 2, W)["highway"]["episodes"][0]
    assert (e["created_by"], e["ego_proper"]) == ("ego", True) and e["end_s"] > e["start_s"] + 0.5


@pytest.mark.parametrize("v_r,v_f", [(25.0, 25.0), (30.0, 20.0), (20.0, 28.0)])
def test_the_profiles_closed_form_is_ad_rss_s_highway_distance(v_r, v_f):
    """lc_common.rules' RSS distance (the regulation profile's) against ad-rss's, the highway set, both roles."""
    from lc_common import rules
    j = RssJudge(2, W, HIGHWAY)
    j.tick(j.scene(car(0.0, 1.85, v_r, i=0), [car(80.0, 1.85, v_f)]))
    assert j.rows[-1]["by"][1][3] == pytest.approx(
        rules.rss_lon_safe_m(v_r, v_f, rules.RSS_HIGHWAY_EGO, rules.RSS_HIGHWAY_OTHER), rel=1e-3, abs=0.01)
    j.tick(j.scene(car(80.0, 1.85, v_f, i=0), [car(0.0, 1.85, v_r)]))
    assert j.rows[-1]["by"][1][3] == pytest.approx(
        rules.rss_lon_safe_m(v_r, v_f, rules.RSS_HIGHWAY_OTHER, rules.RSS_HIGHWAY_EGO), rel=1e-3, abs=0.01)


def test_a_car_closing_in_sideways_on_an_ego_holding_its_lane_is_not_the_egos_doing():
    """sumo_traffic run 241: a SUMO car 20 m behind in the next lane comes to 0.15 m of the ego's side while the
    lateral speed it reports points away (SUMO's sublane model moves cars sideways by position); the ego holds
    its lane centre.  Neither moves toward the other by its speed: before the LAT_STILL_MPS rule the tie was the
    ego's.  The same approach with the ego drifting toward it at 0.3 m/s is the ego's."""
    t = np.round(np.arange(0.0, 4.0 + 1e-9, DT), 10)
    oy = np.interp(t, [0.0, 1.0, 3.0, 4.0], [1.85, 1.85, 3.60, 3.60])     # its body 0.05 m from the ego's side
    for ego_vy, creator in ((0.0, "other"), (0.3, "ego")):
        s = run(lambda t: np.full_like(t, 5.55), lambda t: 20.0, lambda t: 0.0,
                lambda t: -20.0 + 20.0 * t, lambda t: oy, 20.0, t_end=4.0)
        s["others"][1]["vy"] = np.full_like(t, -0.07)                     # reported away from the ego
        s["ego"]["vy"] = np.full_like(t, -ego_vy)                         # toward it (it is to the right)
        e = only(judge_run(s, 2, W)["highway"]["episodes"])
        assert (e["created_by"], e["how"], e["vehicle"]) == (creator, "lateral", 1), ego_vy
