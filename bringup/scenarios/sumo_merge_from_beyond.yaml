name: sumo_merge_from_beyond
description: 'Run 10 of a 100-run sumo_traffic sweep (seed 0), kept as a regression scenario (D45). The ego, back
  in lane 0 after a change to the right, is advised a change left into lane 1 while a SUMO car in lane 2, 14 m ahead
  and 0.5 m/s slower, starts its own change into lane 1 at 12.5 s. With lane roles by the centre alone (thesis Fig.
  3.3: two lanes, nothing beyond the target lane) the car was out of the decision until both were over their lines
  at 14.8 s: the ego entered 5.9 m behind it at a 0.25 s time gap and closed to 0.15 s. Counting a car that merges
  from the lane beyond as in the target lane (lc_common.road.merging_into: over the line within 3 s at its lateral
  speed), the advice turns to abort at 13.5 s, just after the driver began to steer; the driver steers back and
  the ego stays in lane 0, its time gap above 1 s.'
duration_s: 30.0
dt_s: 0.01
seed: 983830
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road:
  lanes: 3
  lane_width_m: 3.7
ego:
  lane: 1
  x_m: 0.0
  v_mps: 19.469631620797433
  set_speed_mps: 27.807087959751925
traffic:
  engine: sumo
  density_veh_per_km_lane: 12.859347322098579
  desired_speed_mps: 19.469631620797433
  speed_dev: 0.02993979457416922
  car_following: Krauss
  lane_change_model: SL2015
  lc_assertive: 1.1294891087407517
  lc_cooperative: 0.5710378342593662
  ahead_m: 800
  behind_m: 300
driver:
  lane_change: on_advice
  reaction_s: 1.0852765661655546
  signal_s: 0.5
  duration_from_advice: true
expect:
  no_collision: true
  min_ttc_s: 1.0
  min_time_gap_s: 1.0
  max_accel_mps2: 3.0
  min_accel_mps2: -8.0
