name: late_signal
description: 'thesis_event3 with a driver who switches the indicator on 1 s after starting to steer (issue 31):
  the change is seen in the lateral motion first, the indicator joins it, and there is one change.'
duration_s: 10.0
dt_s: 0.01
seed: 41
profile: thesis
road:
  lanes: 2
  lane_width_m: 3.7
ego:
  lane: 0
  x_m: 0.0
  v_mps: 25.0
  set_speed_mps: 26.0
  time_gap_s: 1.5
vehicles:
- lane: 0
  x_m: 42.3
  v_mps: 25.0
- lane: 1
  x_m: -30.0
  v_mps: 28.0
driver:
  lane_change: on_advice
  reaction_s: 0.5
  signal_s: 0.5
  steer_gain: 1.2
  duration_from_advice: true
  signal: late
  signal_late_s: 1.0
expect:
  no_collision: true
  lane_changes: 1
  final_lane: 1
  acc_states:
  - CRUISE
  - APPROACH
  - FOLLOW
  - LANE_CHANGE
  - CRUISE
