# Issue 18's family: reactive traffic from SUMO (needs the .[sumo] extra, which the test extras include).
family: sumo_traffic
description: >
  sumo_dense_3lane's road and ego with SUMO's traffic drawn: 8-35 vehicles per km and lane, desired
  speeds of 18-28 m/s with a spread of 0-0.2, IDM or Krauss drivers with SL2015 sublane lane
  changes of an assertiveness of 0.5-3 and a cooperativeness of 0.2-1; the ego's set speed
  24-33 m/s; the driver follows the advice after 0.4-1.2 s. SUMO's seed is the run's seed. 30 s
  per run.
base:
  duration_s: 30.0
  dt_s: 0.01
  seed: 81
  profile: thesis            # the thesis's criteria (lc_sweep --profile regulation: UN R79 / R171)
  road: {lanes: 3, lane_width_m: 3.7}
  ego: {lane: 1, x_m: 0.0, v_mps: 22.0, set_speed_mps: 30.0}
  traffic: {engine: sumo, density_veh_per_km_lane: 20, desired_speed_mps: 22.0, speed_dev: 0.1,
            car_following: IDM, lane_change_model: SL2015, lc_assertive: 1.0, lc_cooperative: 1.0,
            ahead_m: 800, behind_m: 300}
  driver: {lane_change: on_advice, reaction_s: 0.8, signal_s: 0.5, duration_from_advice: true}
params:
  seed: {int: [0, 1000000]}
  ego.set_speed_mps: {uniform: [24.0, 33.0]}
  traffic.density_veh_per_km_lane: {uniform: [8.0, 35.0]}
  traffic.desired_speed_mps: {uniform: [18.0, 28.0]}
  ego.v_mps: {ref: traffic.desired_speed_mps}
  traffic.speed_dev: {uniform: [0.0, 0.2]}
  traffic.car_following: {choice: [IDM, Krauss]}
  traffic.lc_assertive: {uniform: [0.5, 3.0]}
  traffic.lc_cooperative: {uniform: [0.2, 1.0]}
  driver.reaction_s: {uniform: [0.4, 1.2]}
