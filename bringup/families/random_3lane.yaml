family: random_3lane
description: >
  Three lanes, the ego in the middle one (lane 1) closing on vehicle a; a vehicle on each side
  (each there with probability 0.8), anywhere from 60 m behind to 60 m ahead, faster or slower,
  each keeping its speed until it meets someone ahead in its lane and then following with its
  own ACC. The maneuver module chooses the side (left first, right allowed). 12 s per run.
base:
  duration_s: 12.0
  dt_s: 0.01
  seed: 0
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 3, lane_width_m: 3.7}
  ego: {lane: 1, x_m: 0.0, v_mps: 22.0, set_speed_mps: 25.0}
  vehicles:
    - {lane: 1, x_m: 40.0, v_mps: 18.0}                                              # vehicle a
    - {lane: 2, x_m: -20.0, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 25.0}}  # left
    - {lane: 0, x_m: 20.0, v_mps: 20.0, acc: {time_gap_s: 1.5, set_speed_mps: 20.0}}   # right
  driver: {lane_change: on_advice, reaction_s: 1.0, signal_s: 0.5, duration_s: 4.0, steer_gain: 1.0}
  sensor: {noise_pos_m: 0.1, noise_vel_mps: 0.05}
params:
  seed: {int: [0, 1000000]}
  ego.v_mps: {uniform: [18.0, 30.0]}
  ego.set_speed_mps: {uniform: [22.0, 32.0]}
  vehicles.0.x_m: {uniform: [30.0, 110.0]}
  vehicles.0.v_mps: {uniform: [14.0, 26.0]}
  vehicles.1.x_m: {uniform: [-60.0, 60.0]}
  vehicles.1.v_mps: {uniform: [12.0, 32.0]}
  vehicles.1.acc.set_speed_mps: {ref: vehicles.1.v_mps}
  vehicles.2.x_m: {uniform: [-60.0, 60.0]}
  vehicles.2.v_mps: {uniform: [12.0, 32.0]}
  vehicles.2.acc.set_speed_mps: {ref: vehicles.2.v_mps}
  vehicles.2: {present_p: 0.8}
  vehicles.1: {present_p: 0.8}
  driver.reaction_s: {uniform: [0.4, 1.5]}
  driver.duration_s: {uniform: [3.0, 6.0]}
  driver.steer_gain: {uniform: [0.8, 1.2]}
