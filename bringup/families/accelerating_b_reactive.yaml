family: accelerating_b_reactive
description: >
  accelerating_b with a b a real driver would recognise (issue 30): b's driver speeds up by 0-6 m/s
  at 0.5-2.5 m/s^2 from a time of 0-3 s as in accelerating_b, but through its own ACC (lc_acc's
  core, a time gap of 0.9-1.8 s), whose set speed follows that profile: once the ego has merged
  ahead of it, b brakes for the ego instead of running into it. accelerating_b keeps the scripted,
  reckless b for stress tests. 12 s per run.
base:
  duration_s: 12.0
  dt_s: 0.01
  seed: 0
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 2, lane_width_m: 3.7}
  ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 26.0, time_gap_s: 1.5}
  vehicles:
    - {lane: 0, x_m: 42.3, v_mps: 25.0}                                                    # vehicle a
    - {lane: 1, x_m: -30.0, v_mps: 28.0, speed_profile: [[1.5, 28.0], [4.0, 33.0]],
       acc: {time_gap_s: 1.2, set_speed_mps: 28.0}}                                         # vehicle b
  driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, duration_from_advice: true}
params:
  seed: {int: [0, 1000000]}
  ego.set_speed_mps: {uniform: [25.5, 30.0]}
  vehicles.1.x_m: {uniform: [-60.0, -15.0]}
  vehicles.1.v_mps: {uniform: [25.5, 31.0]}
  vehicles.1.acc.set_speed_mps: {ref: vehicles.1.v_mps}
  vehicles.1.acc.time_gap_s: {uniform: [0.9, 1.8]}
  vehicles.1.speed_profile.0.0: {uniform: [0.0, 3.0]}
  vehicles.1.speed_profile.0.1: {ref: vehicles.1.v_mps}
  vehicles.1.speed_profile.1.0: {ref: vehicles.1.speed_profile.0.0, plus: {uniform: [1.0, 4.0]}}
  vehicles.1.speed_profile.1.1: {ref: vehicles.1.v_mps, plus: {uniform: [0.0, 6.0]}}
  driver.reaction_s: {uniform: [0.3, 1.2]}
