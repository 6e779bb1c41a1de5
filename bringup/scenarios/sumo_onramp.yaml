name: sumo_onramp
description: >
  Issue 18: vehicles merging in front of the ego. Two lanes with light SUMO traffic (IDM, SL2015); at x = 450 m an
  on-ramp joins a 250 m acceleration lane to the right of lane 0, and 10 ramp vehicles (40 m apart, 22 m/s) merge
  into lane 0 just as the ego (25 m/s, set 28 m/s, lane 0) gets there. The ramp's acceleration lane is off the
  road for lc_perception (lane -1: no role) until a vehicle is over the line into lane 0. Merging drivers see the
  ego (pushed into SUMO every tick). lc_acc takes a merged vehicle as its lead; the time-gap floor (D40) keeps
  0.5 s when one merges close. The driver keeps lane 0 (lc_maneuver's advice is not taken).
duration_s: 45.0
dt_s: 0.01
seed: 86
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 28.0}
traffic: {engine: sumo, density_veh_per_km_lane: 8, desired_speed_mps: 25.0, speed_dev: 0.1, ahead_m: 800,
          behind_m: 300, onramp: {x_m: 450.0, accel_lane_m: 250.0, vehicles: 10, gap_m: 40.0, speed_mps: 22.0}}
driver: {lane_change: never}     # the ego stays in lane 0, where the ramp's vehicles merge
expect:
  no_collision: true
  min_time_gap_s: 0.5         # the floor (D40)
  min_accel_mps2: -8.0        # the emergency bound
