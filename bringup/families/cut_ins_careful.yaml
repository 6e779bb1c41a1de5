family: cut_ins_careful
description: >
  cut_ins with cutters a real driver would recognise (issue 30): the same distributions, but each cutter
  moves over only once its own gap rule allows, at its drawn time or later: nobody alongside in the
  ego's lane, the vehicle behind it there (the ego) at least 0.6-1.5 s behind and able to match its
  speed braking at 2-4 m/s^2 or less (vehicles[].gap_rule). cut_ins keeps the cutters that move over
  whatever is beside them, for stress tests. 15 s per run.
base:
  duration_s: 15.0
  dt_s: 0.01
  seed: 0
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 2, lane_width_m: 3.7}
  ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 25.0}
  vehicles:
    - {lane: 1, x_m: 30.0, v_mps: 22.0, to_lane: 0, lane_change_at_s: 2.0, lane_change_s: 3.0,
       gap_rule: {time_gap_s: 1.0, decel_mps2: 3.0}}                                        # the cutter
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
