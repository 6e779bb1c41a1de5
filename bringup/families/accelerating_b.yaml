family: accelerating_b
description: >
  Thesis future work (section 6.2): a neighbour that accelerates. thesis_event3's situation
  (the ego following a at 1.5 s, b behind in the left lane and faster: E3, lead b), but b
  speeds up by 0-6 m/s at 0.5-2.5 m/s^2 from a time of 0-3 s, while the maneuver module and the
  plan assume its speed. b does not react (a script): 8 s per run, so that the comparison ends
  before b, faster than the ego's set speed, would run into it (as b_accelerates; SUMO's
  traffic reacts: sumo_traffic).
base:
  duration_s: 8.0
  dt_s: 0.01
  seed: 0
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 2, lane_width_m: 3.7}
  ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 26.0, time_gap_s: 1.5}
  vehicles:
    - {lane: 0, x_m: 42.3, v_mps: 25.0}                                                    # vehicle a
    - {lane: 1, x_m: -30.0, v_mps: 28.0, speed_profile: [[1.5, 28.0], [4.0, 33.0]]}         # vehicle b
  driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, duration_from_advice: true}
params:
  seed: {int: [0, 1000000]}
  ego.set_speed_mps: {uniform: [25.5, 30.0]}
  vehicles.1.x_m: {uniform: [-60.0, -15.0]}
  vehicles.1.v_mps: {uniform: [25.5, 31.0]}
  vehicles.1.speed_profile.0.0: {uniform: [0.0, 3.0]}
  vehicles.1.speed_profile.0.1: {ref: vehicles.1.v_mps}
  vehicles.1.speed_profile.1.0: {ref: vehicles.1.speed_profile.0.0, plus: {uniform: [1.0, 4.0]}}
  vehicles.1.speed_profile.1.1: {ref: vehicles.1.v_mps, plus: {uniform: [0.0, 6.0]}}
  driver.reaction_s: {uniform: [0.3, 1.2]}
