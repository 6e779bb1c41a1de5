name: sumo_floor_braking_lead
description: >
  Run 512 of the 2,000-run sumo_traffic sweep (seed 0), kept as a regression scenario for issue 30's class 4.
  Dense SUMO traffic (33 vehicles per km and lane, IDM, assertive lane changers); the ego enters the new lane
  about 0.6 s behind a SUMO car that then brakes. The time-gap floor (D40) brakes for it. Aimed at exactly
  0.5 s, its braking built up at 25 m/s^3 while the gap closed: 0.494 s at -5.57 m/s^2. Aimed 0.05 s above
  the floor (floor_margin_s) it brakes earlier and more gently: 0.561 s at -5.14 m/s^2.
duration_s: 30.0
dt_s: 0.01
seed: 596974
profile: thesis              # the sweep's profile; --profile regulation: the shipped bounds
road: {lanes: 3, lane_width_m: 3.7}
ego: {lane: 1, x_m: 0.0, v_mps: 26.500850276229713, set_speed_mps: 31.65228370037998}
traffic: {engine: sumo, ahead_m: 800, behind_m: 300, car_following: IDM, density_veh_per_km_lane: 32.502894634380624,
          desired_speed_mps: 26.500850276229713, lane_change_model: SL2015, lc_assertive: 2.1624103588117083,
          lc_cooperative: 0.4642394984818136, speed_dev: 0.018507417826118356}
driver: {lane_change: on_advice, reaction_s: 1.0464396807004903, signal_s: 0.5, duration_from_advice: true}
expect:
  no_collision: true
  min_time_gap_s: 0.5
  min_accel_mps2: -8.0
