name: cut_in
description: >
  A cut-in ahead of the ego: the ego cruises at its set speed (25 m/s) in lane 0; a
  slower car (22 m/s) 30 m ahead in lane 1 changes into lane 0 from t = 2 s over 3 s
  and becomes the ego's lead with a 15 m gap (0.6 s) when it crosses the line. lc_acc
  takes it as vehicle a once lc_perception assigns it to the ego's lane, brakes (emergency
  deceleration allowed below TTC 1.5 s), opens the gap with the transitional law (it is
  far inside d_set-, D37) and settles into following at its time gap.
duration_s: 25.0
dt_s: 0.01
seed: 51
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 25.0}
vehicles:
  - {lane: 1, x_m: 30.0, v_mps: 22.0, to_lane: 0, lane_change_at_s: 2.0, lane_change_s: 3.0}
driver: {lane_change: never}
sensor: {noise_pos_m: 0.2, noise_vel_mps: 0.1}
expect:
  no_collision: true
  acc_states: [CRUISE, APPROACH, FOLLOW]
  min_gap_m: 8.0
  final_lane: 0
  first_maneuver_state: S1_NORMAL_LC
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the cut-in leaves 0.75 s; the time-gap floor keeps 0.5 s (D40; 0.49 s without it)
  max_accel_mps2: 2.0         # ISO 15622
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 25.0         # the floor's braking build-up (D40: acc.floor_jerk_mps3); else ISO 15622's 2.5
