name: event_07
description: >
  Thesis section 3.3, event E7: vehicle b behind, between the ego's speed and the set speed, far enough: accelerate to v_des and lead b. The ego (lane 0) closes on vehicle a
  (18 m/s, 40 m ahead); vehicle b drives in the left lane. The driver changes lane
  on the system's advice. Traffic does not react, so the run is short.
duration_s: 12.0
dt_s: 0.01
seed: 7
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 20.0, set_speed_mps: 25.0}
vehicles:
  - {lane: 0, x_m: 40.0, v_mps: 18.0}       # vehicle a
  - {lane: 1, x_m: -40.0, v_mps: 21.0}       # vehicle b
driver: {lane_change: on_advice, reaction_s: 1.0, signal_s: 0.5, duration_s: 4.0}
expect:
  no_collision: true
  first_maneuver_state: S5_ACCEL_LEAD_B_VDES
