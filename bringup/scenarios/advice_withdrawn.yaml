name: advice_withdrawn
description: >
  Found by the random_2lane sweep (run 163, seed 0; issue 16). E3: b 30 m behind in the left lane at
  28.8 m/s, the ego at 25.9 m/s (set speed 26.25) closing on a slow vehicle a (46 m ahead, 14.8 m/s).
  The change is advised (S3, lead b), but lc_acc has to brake for a meanwhile, the ego falls below the
  speed S3 needs, and the advice is withdrawn (S2) just before the driver, 1.27 s after it, signals.
  Before D41's steer-back for unadvised changes the driver went on and b ran into the ego at 3.8 s;
  now the ERROR carries event abort while the ego's centre is in lane 0, the driver steers back after
  the reaction time, and the ego follows a in lane 0.
duration_s: 12.0
dt_s: 0.01
seed: 264907
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.92, set_speed_mps: 26.25}
vehicles:
  - {lane: 0, x_m: 46.08, v_mps: 14.81}                                                   # vehicle a
  - {lane: 1, x_m: -30.13, v_mps: 28.81, acc: {time_gap_s: 1.44, set_speed_mps: 28.81}}   # vehicle b
driver: {lane_change: on_advice, reaction_s: 1.27, signal_s: 0.5, duration_s: 3.26, steer_gain: 1.2}
sensor: {noise_pos_m: 0.09, noise_vel_mps: 0.07}
expect:
  no_collision: true
  first_maneuver_state: S3_ACCEL_LEAD_B
  final_lane: 0
  min_ttc_s: 1.0
  min_time_gap_s: 0.5
  min_accel_mps2: -8.0
