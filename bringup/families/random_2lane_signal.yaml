# random_2lane (the thesis's situation space) with the indicator and the wander drawn (issue 31).
family: random_2lane_signal
description: >
  random_2lane with the driver's indicator drawn (always, never, late: issue 31) and a lane-keeping
  wander of 0-0.3 m, so a sweep measures the changes seen without the indicator. random_2lane:
  Two lanes. The ego in lane 0 at 18-30 m/s with a set speed of 22-32 m/s closes on vehicle a
  (30-110 m ahead, 14-26 m/s); vehicle b anywhere in the left lane from 60 m behind to 60 m
  ahead, at 12-32 m/s. b keeps its speed until someone is ahead of it in its lane, then follows
  with its own ACC (lc_acc's core, time gap 1-2.2 s), as a driver would: a scripted b running
  into an ego that changed in front of it would be the script's fault, not the system's. The
  driver follows the advice after 0.4-1.5 s and steers a 3-6 s lane change at 0.8-1.2 of that
  pace; the sensor is noisy. 12 s per run.
base:
  duration_s: 12.0
  dt_s: 0.01
  seed: 0
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 2, lane_width_m: 3.7}
  ego: {lane: 0, x_m: 0.0, v_mps: 22.0, set_speed_mps: 25.0}
  vehicles:
    - {lane: 0, x_m: 40.0, v_mps: 18.0}                                              # vehicle a
    - {lane: 1, x_m: -20.0, v_mps: 25.0, acc: {time_gap_s: 1.5, set_speed_mps: 25.0}}  # vehicle b
  driver: {lane_change: on_advice, reaction_s: 1.0, signal_s: 0.5, duration_s: 4.0, steer_gain: 1.0, signal: always,
           signal_late_s: 1.0, wander_m: 0.0}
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
  vehicles.1.acc.time_gap_s: {uniform: [1.0, 2.2]}
  driver.reaction_s: {uniform: [0.4, 1.5]}
  driver.duration_s: {uniform: [3.0, 6.0]}
  driver.steer_gain: {uniform: [0.8, 1.2]}
  sensor.noise_pos_m: {uniform: [0.0, 0.3]}
  sensor.noise_vel_mps: {uniform: [0.0, 0.2]}
  driver.signal: {choice: [always, never, late]}
  driver.wander_m: {uniform: [0.0, 0.3]}
