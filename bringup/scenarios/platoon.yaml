name: platoon
description: >
  A platoon of 8 ACC vehicles: 7 ACC-driven traffic vehicles (lc_acc's core in the
  plant, true positions) and the ego (the lc_acc node through lc_perception) last,
  all at a 1.5 s time gap, 42.3 m apart (h v + length) at 25 m/s behind a lead that
  brakes at -2 m/s^2 from 25 to 15 m/s at t = 5 s and speeds up again at 1 m/s^2
  from t = 20 s (the disturbance of docs/acc.md's in-process platoon test).
  String stability (eq. 2.2.8): the spacing error must not grow down the string.
duration_s: 50.0
dt_s: 0.01
seed: 8
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 30.0, time_gap_s: 1.5}
vehicles:
  - {lane: 0, x_m: 338.4, v_mps: 25.0, speed_profile: [[0, 25], [5, 25], [10, 15], [20, 15], [30, 25]]}
  - {lane: 0, x_m: 296.1, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 30.0, following: true}}
  - {lane: 0, x_m: 253.8, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 30.0, following: true}}
  - {lane: 0, x_m: 211.5, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 30.0, following: true}}
  - {lane: 0, x_m: 169.2, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 30.0, following: true}}
  - {lane: 0, x_m: 126.9, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 30.0, following: true}}
  - {lane: 0, x_m: 84.6, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 30.0, following: true}}
  - {lane: 0, x_m: 42.3, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 30.0, following: true}}
driver: {lane_change: never}
sensor: {noise_pos_m: 0.0, noise_vel_mps: 0.0, dropout_p: 0.0, range_m: 200.0}
expect:
  no_collision: true
  acc_states: [CRUISE, APPROACH, FOLLOW]
  min_time_gap_s: 1.3
  min_accel_mps2: -3.5
  first_maneuver_state: S1_NORMAL_LC
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  max_accel_mps2: 2.0         # ISO 15622
  max_jerk_mps3: 5.0          # lc_acc's bound at low speed (ISO 15622: 2.5 above 20 m/s)
