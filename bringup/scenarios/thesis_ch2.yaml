name: thesis_ch2
description: >
  Thesis section 2.4 (Fig. 2.8-2.11): the ego accelerates from 10 m/s to its 25 m/s
  set speed behind a faster preceding vehicle, which then slows to 15 m/s (10 m/s
  below the ego); the ego approaches, follows at the constant time gap, and the
  driver changes to the free left lane at 60 s, after which the ego cruises again.
  The sensor is noisy (0.3 m, 0.2 m/s) and drops 5 % of the detections; lc_perception tracks.
duration_s: 100.0
dt_s: 0.01
seed: 7
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 10.0, set_speed_mps: 25.0, length_m: 4.8, width_m: 1.8}
vehicles:
  - {lane: 0, x_m: 30.0, v_mps: 28.0, length_m: 4.8, width_m: 1.8,
     speed_profile: [[0.0, 28.0], [12.0, 28.0], [24.0, 15.0], [100.0, 15.0]]}
sensor: {noise_pos_m: 0.3, noise_vel_mps: 0.2, dropout_p: 0.05, range_m: 200.0}
driver: {lane_change: at_time, at_s: 60.0, direction: left, steer_gain: 1.0, duration_s: 5.0, signal_s: 1.0,
         duration_from_advice: true}
expect:
  no_collision: true
  acc_states: [CRUISE, APPROACH, FOLLOW, LANE_CHANGE, CRUISE]
  max_speed_mps: 25.2
  max_accel_mps2: 2.05
  min_accel_mps2: -3.55
  lane_changes: 1
  first_maneuver_state: S1_NORMAL_LC
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
