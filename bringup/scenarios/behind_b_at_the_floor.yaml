name: behind_b_at_the_floor
description: >
  Run 5588 of the 10,000-run random_2lane sweep (seed 0), kept as a regression scenario for issue 30's
  class 3. S6: the ego changes behind b (ACC-driven, 20.2 m/s, 16 m ahead in the target lane) and ends the
  change close behind it. lc_mpc's h_min of 0.5 s is soft (D31), and the time-gap floor aimed at exactly
  0.5 s: 0.484 s for a moment. With the floor aimed 0.05 s above (D40's margin) it is 0.547 s.
duration_s: 12.0
dt_s: 0.01
seed: 307902
profile: thesis              # section 3.2 and the thesis's bounds (the sweep's profile)
road: {lane_width_m: 3.7, lanes: 2}
ego: {lane: 0, set_speed_mps: 22.53925664401877, v_mps: 20.677989058357824, x_m: 0.0}
vehicles:
- {lane: 0, v_mps: 19.237111350588933, x_m: 45.44356665292174}
- acc: {set_speed_mps: 20.219795024301877, time_gap_s: 1.243930876736295}
  lane: 1
  v_mps: 20.219795024301877
  x_m: 16.41908730251754
driver: {duration_s: 3.1252509237920023, lane_change: on_advice, reaction_s: 0.9531721879406373, signal_s: 0.5,
  steer_gain: 0.989181613425838}
sensor: {noise_pos_m: 0.018121010466473995, noise_vel_mps: 0.1847981083903447}
expect: {no_collision: true, lane_changes: 1, final_lane: 1, min_time_gap_s: 0.5}
expect_under:
  regulation:                 # --profile regulation: the change behind b is not advised (S2 WAIT), the ego follows a
    no_collision: true
    first_maneuver_state: S2_WAIT
    lane_changes: 0
    final_lane: 0
    min_time_gap_s: 0.5
