name: steer_back_slow
description: 'Run 9 of the 10,000-run random_2lane sweep (seed 0), kept as a regression scenario. The ego closes
  at 29 m/s on vehicle a (30 m ahead, 13 m/s slower); lc_maneuver advises S7 then S3 while lc_acc brakes at the
  emergency bound for a, so the advised change cannot happen; the advice turns to abort and the driver steers back
  at about 3 m/s with a large wheel angle. Before D44 the bicycle model went unstable there (yaw rate 14.9 rad/s)
  and threw the ego into b: a collision. With the kinematic model below 5 m/s the ego ends behind a in its lane.
  Since D54 the emergency braking is released once a is no longer closed on, and the ego stays above 14 m/s.'
duration_s: 12.0
dt_s: 0.01
seed: 297856
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road:
  lanes: 2
  lane_width_m: 3.7
ego:
  lane: 0
  x_m: 0.0
  v_mps: 29.24542680644541
  set_speed_mps: 26.951609119685465
vehicles:
- lane: 0
  x_m: 30.374409747660085
  v_mps: 15.85199137697503
- lane: 1
  x_m: -49.43178168259653
  v_mps: 28.703050493281726
  acc:
    time_gap_s: 1.3820622031053378
    set_speed_mps: 28.703050493281726
driver:
  lane_change: on_advice
  reaction_s: 0.5347046455940758
  signal_s: 0.5
  duration_s: 5.168672515572728
  steer_gain: 0.9196758012335213
sensor:
  noise_pos_m: 0.013641223214269237
  noise_vel_mps: 0.1315231171412748
expect:
  no_collision: true
  no_unthreatened_braking: true   # D54: the braking ends with the threat (docs/regulation.md, hard braking)
  min_ttc_s: 1.0
  min_time_gap_s: 0.5
  max_accel_mps2: 3.0
  min_accel_mps2: -8.0
