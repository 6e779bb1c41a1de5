name: b_accelerates
description: >
  thesis_event3's situation (E3: b behind and faster, lead b), but b accelerates from
  28 to 33 m/s at 2 m/s^2 while the ego changes lane - the constant-speed assumption of
  the maneuver module (section 3.3) and of the plan no longer holds. lc_mpc predicts b
  at its measured speed every tick, so its follower constraint (D33) sees b coming;
  the ego must stay collision-free. Traffic does not react: b, at 33 m/s, keeps accelerating at nobody's
  command into a lane whose set speed is 26 m/s; lc_mpc keeps the ego ahead of it (the set-speed cap rises to a
  faster follower's speed, D39) until it hands back 1 s after the lateral end (D32); then lc_acc cruises at v_des
  and b would run into the ego at 9.4 s, so the run ends at 8 s (SUMO's reacting traffic: sumo_* scenarios).
duration_s: 8.0
dt_s: 0.01
seed: 43
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 26.0, time_gap_s: 1.5}
vehicles:
  - {lane: 0, x_m: 42.3, v_mps: 25.0}                                   # vehicle a
  - {lane: 1, x_m: -30.0, v_mps: 28.0, speed_profile: [[1.5, 28.0], [4.0, 33.0]]}   # b
driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, duration_from_advice: true}
expect:
  no_collision: true
  first_maneuver_state: S3_ACCEL_LEAD_B
  lane_changes: 1
  acc_states: [CRUISE, APPROACH, FOLLOW, LANE_CHANGE, CRUISE]
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.943       # 0.3 g: lc_mpc's bound in a lane change (D31)
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
expect_under:
  regulation:                 # --profile regulation (issue 29): b 14 m behind at the crossing at 31 m/s, S_rear
    no_collision: true        # 32 m: wait until b has passed, then E1 (S1, b ahead) is advised
    first_maneuver_state: S2_WAIT
    maneuver_states_include: [S2_WAIT, S1_NORMAL_LC]
    acc_states: [CRUISE, APPROACH, FOLLOW]
    lane_changes: 0
    r79_violations: 0
    final_lane: 0
