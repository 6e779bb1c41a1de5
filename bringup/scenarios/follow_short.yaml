name: follow_short
description: >
  Short following check (25 s): the ego at 20 m/s closes on a slower vehicle
  (18 m/s) 70 m ahead (beyond d_max = 60 m), cruises, then, approaches and settles into constant-time-gap following.
  Used by the graph tests; small enough to run several times per test session.
duration_s: 25.0
dt_s: 0.01
seed: 3
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 20.0, set_speed_mps: 25.0}
vehicles:
  - {lane: 0, x_m: 70.0, v_mps: 18.0}
  - {lane: 1, x_m: -30.0, v_mps: 22.0}
driver: {lane_change: never}
sensor: {noise_pos_m: 0.0, noise_vel_mps: 0.0, dropout_p: 0.0, range_m: 200.0}
expect:
  no_collision: true
  acc_states: [CRUISE, APPROACH, FOLLOW]
  max_speed_mps: 25.2
  first_maneuver_state: S5_ACCEL_LEAD_B_VDES
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 1.35        # 0.9 h: following at h = 1.5 s, approach undershoot at most 10 %
  max_accel_mps2: 2.0         # ISO 15622
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.0          # lc_acc's bound at low speed (ISO 15622: 2.5 above 20 m/s)
