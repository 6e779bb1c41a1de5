name: event_04
description: >
  Thesis section 3.3, event E4: vehicle b behind, faster than the set speed and too close: wait. The ego (lane 0) closes on vehicle a
  (18 m/s, 40 m ahead); vehicle b drives in the left lane. The driver changes lane
  on the system's advice. Traffic does not react, so the run is short.
duration_s: 12.0
dt_s: 0.01
seed: 4
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 20.0, set_speed_mps: 25.0}
vehicles:
  - {lane: 0, x_m: 40.0, v_mps: 18.0}       # vehicle a
  - {lane: 1, x_m: -8.0, v_mps: 28.0}       # vehicle b
driver: {lane_change: on_advice, reaction_s: 1.0, signal_s: 0.5, duration_s: 4.0}
expect:
  no_collision: true
  first_maneuver_state: S2_WAIT
  acc_states: [CRUISE, APPROACH, LANE_CHANGE, CRUISE]
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.943       # 0.3 g: lc_mpc's bound in a lane change (D31)
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
