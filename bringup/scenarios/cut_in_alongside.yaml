name: cut_in_alongside
description: >
  Issue 30's class 6, from the R157 cut-in grid (bringup/families/r157_cut_in.yaml): the ego at 30 m/s in
  lane 0, a car 10 m/s slower in the left lane with its rear 5 m ahead of the ego's front when it starts to
  move over (t = 0.5 s) at a constant 1.0 m/s. By the time its body is in the ego's lane the ego is beside it.
  Before D48 lc_acc took it as its lead at gap 0 and braked at the emergency -8 m/s^2 from 1.4 s: the braking
  held the ego beside the cutter, which struck it at 2.41 s. R157's careful driver drives on and avoids it.
  With D48 the cutter is passed: braking cannot keep the ego behind it, driving on clears it sooner than
  braking would, and before its side can reach the ego's at its lateral speed. The ego does not brake at all
  and is by it at 1.3 s: no collision.
duration_s: 10.0
dt_s: 0.01
seed: 0
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 30.0, set_speed_mps: 30.0}
vehicles:
  - {lane: 1, x_m: 14.8, v_mps: 20.0, to_lane: 0, lane_change_at_s: 0.5, lateral: {vy_mps: 1.0}}   # the cutter
driver: {lane_change: never}
expect:
  no_collision: true
  final_lane: 0
  min_accel_mps2: -1.0        # it drives on (the set speed's PI only)
