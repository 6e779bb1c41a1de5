family: cut_ins_reactive
description: >
  cut_ins_careful with cutters that also brake (issue 30): each cutter moves over only once its own gap
  rule allows, as in cut_ins_careful, and its speed is kept by its own ACC (lc_acc's law, a time gap of
  1.0-2.0 s, its set speed its starting speed): once it is behind the ego in the ego's lane it brakes for
  the ego as a driver would. In cut_ins_careful the cutter keeps its speed whatever is ahead of it, and
  3 of its 1,000 runs (12806c8) end with the ego struck from behind while slowing to its set speed.
  15 s per run.
base:
  duration_s: 15.0
  dt_s: 0.01
  seed: 0
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 2, lane_width_m: 3.7}
  ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 25.0}
  vehicles:
    - {lane: 1, x_m: 30.0, v_mps: 22.0, to_lane: 0, lane_change_at_s: 2.0, lane_change_s: 3.0,
       gap_rule: {time_gap_s: 1.0, decel_mps2: 3.0}, acc: {time_gap_s: 1.5, set_speed_mps: 22.0}}  # the cutter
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
  vehicles.0.gap_rule.time_gap_s: {uniform: [0.6, 1.5]}
  vehicles.0.gap_rule.decel_mps2: {uniform: [2.0, 4.0]}
  vehicles.0.acc.time_gap_s: {uniform: [1.0, 2.0]}
  vehicles.0.acc.set_speed_mps: {ref: vehicles.0.v_mps}
