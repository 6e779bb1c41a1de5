name: event_03
description: >
  Thesis section 3.3, event E3: vehicle b behind, faster than the set speed but within v_T, far enough for TTC and TIV: accelerate and lead b. The ego (lane 0) closes on vehicle a
  (18 m/s, 65 m ahead); vehicle b drives in the left lane. The driver changes lane
  on the system's advice. Traffic does not react: b, faster than the set speed, would
  catch up once the ego cruises at v_des again after the change, so the run ends at 8 s.
duration_s: 8.0
dt_s: 0.01
seed: 3
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 23.0, set_speed_mps: 25.0}
vehicles:
  - {lane: 0, x_m: 65.0, v_mps: 18.0}       # vehicle a
  - {lane: 1, x_m: -25.0, v_mps: 26.5}       # vehicle b
driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, duration_s: 4.0}
expect:
  no_collision: true
  first_maneuver_state: S3_ACCEL_LEAD_B
  acc_states: [CRUISE, APPROACH, LANE_CHANGE, CRUISE]
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.943       # 0.3 g: lc_mpc's bound in a lane change (D31)
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
expect_under:
  regulation:                 # --profile regulation (issue 29): b 13 m behind at the crossing, S_rear 26 m: wait
    no_collision: true        # until b has passed; E1 (S1, b ahead) then waits for RSS's distance to b for a
    first_maneuver_state: S2_WAIT   # driver who may steer in 2.5 s, and D53's 2 m (D52; the run ends first)
    maneuver_states_include: [S8_CRUISE, S2_WAIT]
    acc_states: [CRUISE, APPROACH]
    lane_changes: 0
    r79_violations: 0
    final_lane: 0
