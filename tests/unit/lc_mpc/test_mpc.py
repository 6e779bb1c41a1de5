"""lc_mpc core (thesis ch. 5) in closed loop with the plant: constraints, convergence,
and the behaviour of section 1.2 (faster steering -> accelerate, slower -> decelerate)."""
import numpy as np
import pytest

from lc_common.params import build
from lc_common.vehicle import VehicleParams
from lc_mpc.core import LongitudinalMpc, MpcParams, PlanClock, Reference, TrajectoryError
from lc_sim.models import V, X, rk4_step
from mpc_cases import REF, REQ, TR

VEH = VehicleParams()
P = build(MpcParams, {})
#: the thesis's MPC without D31's acceleration bound (Table 4.1's plan peaks at 3.7 m/s^2 > 0.3 g)
THESIS = build(MpcParams, {"a_min_mps2": -12.0, "a_max_mps2": 12.0})


def closed_loop(gain, seconds=None, leads=(), delay_s=0.0, params=P, follower=None, pace_min=0.0):
    """The MPC on the plant; the driver steers the plan's lateral profile at ``gain`` times
    its pace, starting ``delay_s`` after the change began."""
    mpc = LongitudinalMpc(params, VEH.mass_kg, VEH.damping_n_s_per_m)
    mpc.reset(VEH.damping_n_s_per_m * 25.0)
    clock = PlanClock(REF, pace_min=pace_min)
    s = np.array([0.0, 1.85, 0.0, 25.0, 0.0, 0.0])
    out = {"t": [], "F": [], "v": [], "a": [], "err": [], "ok": []}
    t = 0.0
    end = seconds if seconds is not None else REQ.T_s / gain + 1.0 + delay_s
    while t < end - 1e-9:
        y = np.interp(min(max(t - delay_s, 0.0) * gain, REQ.T_s), TR.t, TR.y[0])   # the driver's lateral position
        r = clock.horizon(t, y, params.np_steps, params.tick_s)
        out["err"].append(s[X] - clock.x_ref(clock.tau(t, y)))
        fol = None if follower is None else (follower[0] + follower[1] * t, follower[1], 4.8)
        res = mpc.step(np.array([s[X], s[V]]), r, [(x0 + v * t, v, 4.8) for x0, v in leads], fol)
        out["a"].append((res.force_n - VEH.damping_n_s_per_m * s[V]) / VEH.mass_kg)
        for _ in range(5):
            s = rk4_step(VEH, "point_mass", s, res.force_n, 0.0, P.tick_s / 5)
        out["t"].append(t)
        out["F"].append(res.force_n)
        out["v"].append(s[V])
        out["ok"].append(res.ok)
        t += P.tick_s
    return {k: np.array(v) for k, v in out.items()}


@pytest.mark.parametrize("solver", ["daqp", "osqp"])
@pytest.mark.parametrize("gain", [1.0, 1.2, 0.8])
def test_constraints_hold_on_every_step(gain, solver):
    r = closed_loop(gain, params=build(MpcParams, {"solver": solver}))
    assert r["ok"].all()
    assert r["F"].max() <= P.f_max_n and r["F"].min() >= P.f_min_n                 # eq. 5.2.1
    dF = np.diff(np.concatenate([[VEH.damping_n_s_per_m * 25.0], r["F"]]))
    assert np.abs(dF).max() <= P.df_max_n + 1e-9
    assert r["v"].min() >= P.v_min_mps - 1e-6 and r["v"].max() <= P.v_max_mps
    assert r["a"].max() <= P.a_max_mps2 + 1e-6 and r["a"].min() >= P.a_min_mps2 - 1e-6   # D31


def test_acceleration_bound_binds_when_the_plan_needs_more():
    """With a 1 m/s^2 bound the 25 -> 28 m/s plan (peak ~1.6 m/s^2) is tracked at the bound, never beyond."""
    tight = build(MpcParams, {"a_max_mps2": 1.0, "a_min_mps2": -1.0})
    r = closed_loop(1.0, params=tight)
    assert r["a"].max() == pytest.approx(1.0, abs=0.02)
    assert r["a"].min() >= -1.0 - 1e-6


def test_a_late_driver_translates_the_plan_instead_of_braking():
    """D30: the driver signals but steers 1.5 s later; read literally the look-up would hold x at
    x(tau_lo) and brake to a stop.  The translated plan keeps the speed and tracks once they steer."""
    r = closed_loop(1.0, delay_s=1.5, seconds=REQ.T_s + 3.5)
    k = int(1.5 / P.tick_s)
    assert r["v"][:k].min() > 25.0 - 0.3            # no braking while waiting for the driver
    assert r["v"].min() > 25.0                       # (literally read: v -> 0 while y stays put)
    assert np.abs(r["err"]).max() < 1.0              # catching up at the 0.3 g bound after the wait
    assert abs(r["err"][-1]) < 0.05 and r["v"][-1] == pytest.approx(28.0, abs=0.1)


def test_tracking_error_converges_when_the_driver_steers_as_planned():
    r = closed_loop(1.0, seconds=REQ.T_s + 2.0)
    assert np.abs(r["err"]).max() < 0.3
    assert abs(r["err"][-1]) < 0.05 and r["v"][-1] == pytest.approx(28.0, abs=0.1)


def test_faster_steering_accelerates_slower_steering_decelerates():
    """Section 1.2: the driver ahead of the plan laterally -> speed up, behind -> slow down."""
    nominal, fast, slow = (closed_loop(g, params=THESIS) for g in (1.0, 1.2, 0.8))
    k = int(1.5 / P.tick_s)                                   # mid-change, same time
    assert fast["v"][k] > nominal["v"][k] + 0.3
    assert slow["v"][k] < nominal["v"][k] - 0.3
    assert fast["F"][:k].mean() > nominal["F"][:k].mean() > slow["F"][:k].mean()


def test_a_pace_bound_keeps_a_slow_driver_from_slowing_the_reference():
    """D35: with pace_min = 1 the look-up may not make x_ref slower than the plan's own pace:
    for a driver at 0.8 the reference moves at the plan's speed v(tau) (the lag in tau is
    translated), so the ego is not slowed; a faster driver is not affected."""
    slow0, slow1 = closed_loop(0.8, params=THESIS), closed_loop(0.8, params=THESIS, pace_min=1.0)
    nominal = closed_loop(1.0, params=THESIS)
    k = int(1.5 / P.tick_s)
    assert slow0["v"][k] < nominal["v"][k] - 0.3                  # as written: slowed
    assert slow1["v"][k] > slow0["v"][k] + 0.3                      # bounded: not slowed that much
    assert np.abs(slow1["err"]).max() < 1.0                         # and it tracks that reference
    fast0, fast1 = closed_loop(1.2, params=THESIS), closed_loop(1.2, params=THESIS, pace_min=1.0)
    np.testing.assert_allclose(fast1["F"], fast0["F"])             # ahead of the plan: the look-up as written
    # the reference itself: never slower than v(tau) per tick while the driver lags
    clock = PlanClock(REF, pace_min=1.0)
    xs = []
    for t in np.arange(0.0, REQ.T_s / 0.8 + 1.0, P.tick_s):    # through s_hi (at 3.65 s) and the end
        y = float(np.interp(min(0.8 * t, REQ.T_s), TR.t, TR.y[0]))
        xs.append((clock.x_ref(clock.tau(t, y)), REF.v_at(clock.tau(t, y))))
    dx = np.diff([x for x, _ in xs]) / P.tick_s
    v = np.array([v for _, v in xs])
    assert np.all(dx >= np.minimum(v[:-1], v[1:]) - 0.02)          # at least the plan's speed over the tick


@pytest.mark.parametrize("gain", [0.8, 1.2])
def test_the_reference_does_not_stall_where_the_look_up_hands_over_to_the_clock(gain):
    """D29: past s_hi (95 % of the lateral distance) tau runs on with the clock.  It starts
    from the tick's own look-up: the driver is already past s_hi then, and starting from
    tau(s_hi) held x_ref back by up to 1 m for one tick - a step the MPC braked for.  Over
    every tick the reference moves at least at the plan's speed for a driver at or above the
    plan's pace (1.2 as written; 0.8 with D35's bound)."""
    clock = PlanClock(REF, pace_min=1.0 if gain < 1.0 else 0.0)
    xs, vs = [], []
    for t in np.arange(0.0, REQ.T_s / gain + 1.0, P.tick_s):
        tau = clock.tau(t, float(np.interp(min(gain * t, REQ.T_s), TR.t, TR.y[0])))
        xs.append(clock.x_ref(tau))
        vs.append(REF.v_at(tau))
    dx, v = np.diff(xs) / P.tick_s, np.array(vs)
    assert np.all(dx >= np.minimum(v[:-1], v[1:]) - 0.02)


def test_soft_gap_to_a_lead_keeps_the_qp_feasible_and_the_ego_back():
    """A lead 30 m ahead at 24 m/s: the reference would run into it; the slack keeps it solvable."""
    r = closed_loop(1.0, seconds=4.0, leads=[(30.0, 24.0)])
    assert r["ok"].all()
    x = np.cumsum(np.concatenate([[0.0], r["v"][:-1]])) * P.tick_s
    gap = 30.0 + 24.0 * r["t"] - x - 4.8
    assert gap.min() > 0.8 * P.h_min_s * 24.0     # roughly the h_min time gap, softened


def test_bad_trajectories_are_refused():
    t = np.linspace(0, 3, 10)
    with pytest.raises(TrajectoryError, match="fewer than 2"):
        Reference.from_arrays([0.0], [0.0], [0.0], 25.0)
    with pytest.raises(TrajectoryError, match="monotonic"):
        Reference.from_arrays(t, 25 * t, 1.85 + np.sin(t), 25.0)
    with pytest.raises(TrajectoryError, match="non-finite"):
        Reference.from_arrays(t, np.full(10, np.nan), np.linspace(1.85, 5.55, 10), 25.0)


def test_failed_solve_falls_back_to_a_bounded_move():
    """A solve cut off by the time limit (OSQP at eps 1e-8 in 10 us cannot finish) holds the
    force applied, within dF; so does a NaN reference, which no solver gets to see."""
    mpc = LongitudinalMpc(build(MpcParams, {"solver": "osqp", "time_limit_s": 1e-5, "eps": 1e-8}), VEH.mass_kg,
                          VEH.damping_n_s_per_m)
    mpc.reset(500.0)
    res = mpc.step(np.array([0.0, 25.0]), REF.horizon(0.0, P.np_steps, P.tick_s), [])
    assert not res.ok and "time limit" in res.status
    assert res.force_n == 500.0
    # a NaN reference cannot be solved: the fallback holds within dF and says so
    mpc = LongitudinalMpc(P, VEH.mass_kg, VEH.damping_n_s_per_m)
    mpc.reset(500.0)
    bad = mpc.step(np.array([0.0, 25.0]), np.full(P.np_steps, np.nan), [])
    assert not bad.ok and "non-finite" in bad.status and bad.force_n == 500.0


def test_a_slow_driver_does_not_slow_the_ego_into_the_follower():
    """D33: the look-up slows the ego for a driver steering at 0.8 x the plan's pace; with a
    faster vehicle behind in the target lane (b at 30 m/s, 25 m back) that would close the gap
    below the TIV the maneuver planned with.  The follower constraint keeps the ego ahead."""
    x_b0, v_b = -25.0, 30.0
    free = closed_loop(0.8, seconds=REQ.T_s / 0.8)
    kept = closed_loop(0.8, seconds=REQ.T_s / 0.8, follower=(x_b0, v_b))
    x_free = np.cumsum(np.concatenate([[0.0], free["v"][:-1]])) * P.tick_s
    x_kept = np.cumsum(np.concatenate([[0.0], kept["v"][:-1]])) * P.tick_s
    gap_free = x_free - (x_b0 + v_b * free["t"]) - 4.8
    gap_kept = x_kept - (x_b0 + v_b * kept["t"]) - 4.8
    assert gap_free.min() < P.h_min_s * v_b                  # unconstrained: inside b's time gap
    assert gap_kept.min() > 0.8 * P.h_min_s * v_b            # kept (soft) at about h_min v_b
    assert kept["ok"].all()


def _drive_as_planned(tr, until_s):
    """Feed Tracking a driver on the plan's lateral profile, the ego on its x, up to until_s."""
    for t in np.arange(0.0, until_s - 1e-9, P.tick_s):
        y = float(np.interp(t, TR.t, TR.y[0]))
        assert tr.update(t, float(REF.x_at(np.array([t]))[0]), y, 25.0, lateral_end=False)[0] is None


def test_tracking_releases_when_settled_or_at_the_timeout():
    """D32: after the lateral end the MPC keeps the ego until it is on the plan's end state
    (|x - x_ref| < 0.5 m and |v - v_ref| < 0.3 m/s), held back by a gap constraint at the
    reference speed, or at the timeout - never before the lateral end."""
    from lc_mpc.core import SettleParams, Tracking
    sp = build(SettleParams, {"timeout_s": 2.0})
    t, y_end = REQ.T_s, float(TR.y[0][-1])
    x_plan = float(REF.x_at(np.array([t]))[0])
    tr = Tracking(PlanClock(REF), 0.0, sp)
    _drive_as_planned(tr, t)
    why, tau, x_ref = tr.update(t, x_plan + 0.2, y_end, 28.1, lateral_end=True)
    # a driver on the plan: plan time is the clock (D29), so the lateral end is the plan's end state
    assert why == "settled" and tau == pytest.approx(t) and x_ref == pytest.approx(x_plan, abs=1e-6)
    assert tr.record["final_error_m"] == pytest.approx(0.2, abs=1e-6)
    # a driver 25 % faster reaches the lateral end at 0.8 T, exactly on x_ref and at v_ref (a
    # twin clock fed the same inputs says what they are): not the plan's end state while
    # tau < T - released on the first tick with tau >= T (D35)
    tr, twin, whys, ended = Tracking(PlanClock(REF), 0.0, sp), PlanClock(REF), [], False
    for k in range(int(np.ceil(t / P.tick_s)) + 5):
        tk = k * P.tick_s
        y = float(np.interp(min(1.25 * tk, t), TR.t, TR.y[0]))
        tau_twin = twin.tau(tk, y)
        v_ref = REF.vx_end if tau_twin >= t else REF.v_at(tau_twin)
        end_now = 1.25 * tk >= t and not ended                      # the driver reaches y_end at 0.8 T
        ended = ended or end_now
        why, tau, _ = tr.update(tk, twin.x_ref(tau_twin), y, v_ref, lateral_end=end_now)
        whys.append((tk, why, tau, end_now))
        if why:
            break
    t_end = next(tk for tk, _, _, e in whys if e)
    assert t_end == pytest.approx(0.8 * t, abs=P.tick_s) and whys[-1][0] > t_end + P.tick_s  # kept after the lateral end
    assert why == "settled" and tau >= t and tau - P.tick_s < t        # the first tick with tau >= T
    assert all(w is None for _, w, _, _ in whys[:-1])
    tr = Tracking(PlanClock(REF), 0.0, sp)                       # 3 m behind: kept until the timeout
    _drive_as_planned(tr, t)
    assert tr.update(t, x_plan - 3.0, y_end, 28.0, lateral_end=True)[0] is None
    assert tr.update(t + 1.95, x_plan - 3.0 + 28.0 * 1.95, y_end, 28.0, lateral_end=False)[0] is None
    assert tr.update(t + 2.0, x_plan - 3.0 + 28.0 * 2.0, y_end, 28.0, lateral_end=False)[0] == "timeout"
    tr = Tracking(PlanClock(REF), 0.0, sp)                       # 3 m behind, held by a gap constraint
    _drive_as_planned(tr, t)
    # at the plan's end state (tau = T) and at its speed, but 3 m back: settled, because held
    assert tr.update(t, x_plan - 3.0, y_end, 28.0, lateral_end=True, gap_limited=True)[0] == "settled"
    tr = Tracking(PlanClock(REF), 0.0, sp)                       # on the plan mid-change: no release
    _drive_as_planned(tr, t - 1.0)


def test_the_brake_margin_leaves_a_fast_closing_lead_at_the_comfort_deceleration():
    """D50 (random_3lane run 17 under regulation): a lead 55 m ahead at 13 m/s, the ego at 25 m/s on the plan's
    25 -> 28 m/s reference, moves bounded to -2 m/s^2 (R171 6.2.4.3).  Shedding 12 m/s at 2 m/s^2 takes 6 s and
    closes 12^2 / (2 * 2) = 36 m of the 50.2 m gap; the time gap alone is active only within the 2.5 s horizon,
    by when that is too late.  Without the margin the MPC first follows the reference up (0.3 g) and then, at its
    2 m/s^2, runs into the lead; with it the first move brakes and the ego ends behind it at about h_min."""
    def run(margin):
        prm = build(MpcParams, {"a_min_mps2": -2.0, "h_min_s": 0.6, "brake_margin_mps2": margin})
        r = closed_loop(1.0, seconds=8.0, leads=[(55.0, 13.0)], params=prm)
        x = np.cumsum(np.concatenate([[0.0], r["v"][:-1]])) * P.tick_s
        return r, 55.0 + 13.0 * r["t"] - x - 4.8
    r, gap = run(0.0)
    assert r["a"][0] > 1.0 and gap.min() < 0.0                        # the time gap alone: into the lead
    r, gap = run(2.0)
    assert r["ok"].all() and r["a"][0] < -1.5 and r["a"].min() >= -2.0 - 1e-6
    assert gap.min() > 0.9 * 0.6 * 13.0                               # behind it at about h_min, never closer


def test_the_brake_margin_is_the_distance_to_shed_the_closing_speed_and_nothing_when_not_closing():
    mpc = LongitudinalMpc(build(MpcParams, {"brake_margin_mps2": 2.0}), VEH.mass_kg, VEH.damping_n_s_per_m)
    m = mpc.brake_margin(np.array([25.0, 20.0, 13.0, 10.0]), 13.0)
    assert m.tolist() == [144.0 / 4.0, 49.0 / 4.0, 0.0, 0.0]
    off = LongitudinalMpc(P, VEH.mass_kg, VEH.damping_n_s_per_m)
    assert not off.brake_margin(np.full(P.np_steps, 30.0), 13.0).any()    # the thesis: the time gap alone
