name: target_lane_intrusion
description: >
  Issue 17 item 4: a car moves into the ego's target lane while the ego changes into it. The ego (25 m/s, set
  30 m/s) closes on a slow vehicle a (20 m/s) in lane 0; lane 1 is free, the system advises a change to the left
  and the driver begins it. A car c in lane 2 (22 m/s) then changes into lane 1 just ahead of the ego. Before
  the ego is over the line lc_maneuver tells the driver to abort (D41: c breaks the start indicators, TIV <
  0.5 s; since D45 already while c is merging, at 1.85 s instead of 2.65 s); the driver steers back after the
  reaction time; lc_mpc lets go at the abort; lc_acc follows a again.
  Below every controller the time-gap floor (D40) keeps the time gap to c and a above 0.5 s, braking
  beyond the comfort bound if needed (down to the emergency bound).
duration_s: 20.0
dt_s: 0.01
seed: 71
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 3, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 30.0}
vehicles:
  - {lane: 0, x_m: 60.0, v_mps: 20.0}                                                     # vehicle a
  - {lane: 2, x_m: 24.0, v_mps: 22.0, to_lane: 1, lane_change_at_s: 1.5, lane_change_s: 2.0}   # vehicle c
driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, duration_from_advice: true}
expect:
  no_collision: true
  final_lane: 0
  min_time_gap_s: 0.5         # the floor (D40): issue 17 saw 0.34 s in this situation
  min_accel_mps2: -8.0        # the emergency bound, not beyond
