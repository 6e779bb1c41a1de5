name: cut_in_alongside_slow
description: >
  Issue 30's class 6, the slow variant: the same cutter (10 m/s slower than the ego's 30 m/s) 20 m ahead
  when it starts to move over at 0.5 m/s. Before D48 lc_acc braked at -8 m/s^2 for it once the ego was
  alongside and the cutter struck the ego's side at 4.31 s. With D48 the ego drives on past it without
  braking: no collision.
duration_s: 10.0
dt_s: 0.01
seed: 0
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 30.0, set_speed_mps: 30.0}
vehicles:
  - {lane: 1, x_m: 29.8, v_mps: 20.0, to_lane: 0, lane_change_at_s: 0.5, lateral: {vy_mps: 0.5}}   # the cutter
driver: {lane_change: never}
expect:
  no_collision: true
  final_lane: 0
  min_accel_mps2: -1.0
