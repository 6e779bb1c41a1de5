name: unsignalled_unsafe
description: unsafe_signal's geometry (b 6 m ahead in the left lane, 2 m/s slower) and a driver who steers left
  at 2 s without the indicator (issue 31). lc_maneuver sees the change in the lateral motion (lc_common.lanechange)
  and answers ERROR (steer back); this driver ignores it, as unsafe_signal's does, and lc_acc's fallback brakes
  for b once the change is seen.
duration_s: 14.0
dt_s: 0.01
seed: 71
profile: thesis
road:
  lanes: 2
  lane_width_m: 3.7
ego:
  lane: 0
  x_m: 0.0
  v_mps: 25.0
  set_speed_mps: 25.0
vehicles:
- lane: 1
  x_m: 15.0
  v_mps: 23.0
driver:
  lane_change: at_time
  at_s: 2.0
  direction: left
  duration_s: 5.0
  signal_s: 0.5
  abort_on_advice: false
  signal: never
expect:
  no_collision: true
  no_unthreatened_braking: true   # D54: the braking ends with the threat (docs/regulation.md, hard braking)
  lane_changes: 1
  final_lane: 1
