name: three_lane
description: >
  Three lanes, traffic on both sides (section 6.2's "more realistic traffic"). The ego
  (middle lane, 25 m/s, set 30 m/s) closes on a slow vehicle a (20 m/s). On the left,
  vehicle b drives alongside the ego at the ego's speed (E12: wait); on the right,
  vehicle c is 80 m ahead at 27 m/s. The system advises the right lane, the only
  one open, and the driver changes on the advice. (Past vehicle a the system would
  advise going back to the middle lane, left of the slower c; the run ends at 11 s.)
duration_s: 11.0
dt_s: 0.01
seed: 31
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 3, lane_width_m: 3.7}
ego: {lane: 1, x_m: 0.0, v_mps: 25.0, set_speed_mps: 30.0}
vehicles:
  - {lane: 1, x_m: 70.0, v_mps: 20.0}       # vehicle a
  - {lane: 2, x_m: 1.0, v_mps: 25.0}        # b, alongside on the left
  - {lane: 0, x_m: 80.0, v_mps: 27.0}       # c, ahead on the right
driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, duration_from_advice: true}
expect:
  no_collision: true
  final_lane: 0
  lane_changes: 1
  lane_change_min_time_gap_s: 0.45
  acc_states: [CRUISE, APPROACH, LANE_CHANGE, APPROACH]
  first_maneuver_state: S4_ACCEL_FOLLOW_B
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.943       # 0.3 g: lc_mpc's bound in a lane change (D31)
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
