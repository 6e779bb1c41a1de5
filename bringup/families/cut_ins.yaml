family: cut_ins
description: >
  A car cuts in ahead of the ego from the left lane: 5-60 m ahead, 15-30 m/s, starting its
  2-5 s lane change at 1-6 s; a slower vehicle a further ahead in the ego's lane half of the
  time, never slower than the cutter (both are scripts: a cutter running into a would end the run
  for a reason that is not the ego's). The ego's driver does not change lanes. What counts is lc_acc's answer: the time-gap
  floor (D40) and the emergency braking. A cut-in closer than the floor's 0.5 s at the moment
  it crosses the line is a time-gap failure that no ego control can prevent (reported by kind).
  15 s per run.
base:
  duration_s: 15.0
  dt_s: 0.01
  seed: 0
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 2, lane_width_m: 3.7}
  ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 25.0}
  vehicles:
    - {lane: 1, x_m: 30.0, v_mps: 22.0, to_lane: 0, lane_change_at_s: 2.0, lane_change_s: 3.0}   # the cutter
    - {lane: 0, x_m: 120.0, v_mps: 20.0}                                                        # vehicle a
  driver: {lane_change: never}
  sensor: {noise_pos_m: 0.1, noise_vel_mps: 0.05}
params:
  seed: {int: [0, 1000000]}
  ego.v_mps: {uniform: [18.0, 32.0]}
  ego.set_speed_mps: {uniform: [20.0, 33.0]}
  vehicles.0.x_m: {uniform: [5.0, 60.0]}
  vehicles.0.v_mps: {uniform: [15.0, 30.0]}
  vehicles.0.lane_change_at_s: {uniform: [1.0, 6.0]}
  vehicles.0.lane_change_s: {uniform: [2.0, 5.0]}
  vehicles.1.x_m: {uniform: [70.0, 200.0]}
  vehicles.1.v_mps: {ref: vehicles.0.v_mps, plus: {uniform: [0.0, 5.0]}}
  vehicles.1: {present_p: 0.5}
