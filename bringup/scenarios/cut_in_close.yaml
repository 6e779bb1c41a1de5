name: cut_in_close
description: >
  Found by the cut_ins sweep (run 33, seed 11; issue 16). A car 27 m ahead in the left lane at 20.9 m/s
  cuts in over 3.1 s from 1.9 s, while the ego accelerates from 22.3 m/s towards its set speed of 31.4.
  Before D43 lc_acc took it as its lead only once its centre was over the line: the time gap fell to
  0.15 s (TTC 0.99 s) with the ego braking at the emergency -8 m/s^2. Now it is a lead once its body will be
  0.3 m into the ego's lane within 1 s at its lateral speed: the time gap stays above 0.5 s (0.525 s, at
  -7.6 m/s^2).
duration_s: 15.0
dt_s: 0.01
seed: 92340
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 22.31, set_speed_mps: 31.42}
vehicles:
  - {lane: 1, x_m: 27.27, v_mps: 20.87, to_lane: 0, lane_change_at_s: 1.93, lane_change_s: 3.12}   # the cutter
  - {lane: 0, x_m: 106.33, v_mps: 25.43}                                                          # vehicle a
driver: {lane_change: never}
sensor: {noise_pos_m: 0.1, noise_vel_mps: 0.05}
expect:
  no_collision: true
  no_unthreatened_braking: true   # D54: the braking ends with the threat (docs/regulation.md, hard braking)
  min_time_gap_s: 0.5
  min_ttc_s: 1.0
  min_accel_mps2: -8.0
  final_lane: 0
