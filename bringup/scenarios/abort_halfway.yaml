name: abort_halfway
description: >
  The driver gives up half way. The ego (25 m/s, set 30 m/s) closes on a slow vehicle a
  (20 m/s); the left lane is free, the system advises the change and the driver begins
  it, but at half the lateral distance switches the indicator off and steers back. Every
  node sees the abort on the same tick (indicator off before the lane line,
  lc_common.lanechange): lc_mpc releases the ego at once and lc_acc ends LANE_CHANGE and
  follows vehicle a again - the plan for the original lane is lc_acc's following law.
duration_s: 20.0
dt_s: 0.01
seed: 61
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 30.0}
vehicles:
  - {lane: 0, x_m: 70.0, v_mps: 20.0}       # vehicle a
driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, duration_from_advice: true, abort_at_progress: 0.5}
expect:
  acc_states: [CRUISE, APPROACH, LANE_CHANGE, APPROACH, FOLLOW]   # back behind a: E14 with E1 -> APPROACH (D36); no E2 while over the line (D34)
  no_collision: true
  final_lane: 0
  lane_changes: 1
  first_maneuver_state: S1_NORMAL_LC
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.943       # 0.3 g: lc_mpc's bound in a lane change (D31)
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
