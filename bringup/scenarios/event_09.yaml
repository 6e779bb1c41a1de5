name: event_09
description: >
  Thesis section 3.3, event E9: vehicle b ahead and slower than vehicle a: wait (until the ego has passed it). The ego (lane 0) closes on vehicle a
  (18 m/s, 40 m ahead); vehicle b drives in the left lane. The driver changes lane
  on the system's advice. Traffic does not react, so the run is short.
duration_s: 12.0
dt_s: 0.01
seed: 9
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 20.0, set_speed_mps: 25.0}
vehicles:
  - {lane: 0, x_m: 40.0, v_mps: 18.0}       # vehicle a
  - {lane: 1, x_m: 30.0, v_mps: 15.0}       # vehicle b
driver: {lane_change: on_advice, reaction_s: 1.0, signal_s: 0.5, duration_s: 4.0}
expect:
  no_collision: true
  first_maneuver_state: S2_WAIT
  acc_states: [CRUISE, APPROACH, FOLLOW]
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 1.35        # 0.9 h: following at h = 1.5 s, approach undershoot at most 10 %
  max_accel_mps2: 2.0         # ISO 15622
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.0          # lc_acc's bound at low speed (ISO 15622: 2.5 above 20 m/s)
