# UN R157's cut-in grid (the ALKS logical scenarios, asam-oss/OSC-ALKS-scenarios
# ALKS_Scenario_4.4_1_CutInNoCollision_Variation, at highway speed as ../shared/standards.md says):
# each run draws one cell of the grid. Run it once with the system and once with R157's careful driver
# (bench/r157_compare.py does both, same seed, and counts the cells each avoids).
family: r157_cut_in
description: >
  Two lanes. The ego in lane 0 at 20-36 m/s (its set speed) with nothing ahead; a slower car
  (10-50 km/h slower) in the left lane, dx0 = 0-60 m ahead of the ego's front, moves into the
  ego's lane at a constant lateral speed of 0.5-3.0 m/s from t = 0.5 s. The ego's driver keeps
  the lane. 10 s per run, no sensor noise.
base:
  duration_s: 10.0
  dt_s: 0.01
  seed: 0
  road: {lanes: 2, lane_width_m: 3.7}
  ego: {lane: 0, x_m: 0.0, v_mps: 30.0, set_speed_mps: 30.0}
  vehicles:
    - {lane: 1, x_m: 24.8, v_mps: 22.0, to_lane: 0, lane_change_at_s: 0.5, lateral: {vy_mps: 1.0}}   # the cutter
  driver: {lane_change: never}
params:
  ego.v_mps: {choice: [20.0, 24.0, 28.0, 32.0, 36.0]}
  ego.set_speed_mps: {ref: ego.v_mps}
  vehicles.0.v_mps: {ref: ego.v_mps, plus: {choice: [-13.89, -11.11, -8.33, -5.56, -2.78]}}
  vehicles.0.x_m: {choice: [4.8, 14.8, 24.8, 34.8, 44.8, 54.8, 64.8]}      # its centre: dx0 (its rear to the ego's front, 0-60 m) + 4.8
  vehicles.0.lateral.vy_mps: {choice: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]}
