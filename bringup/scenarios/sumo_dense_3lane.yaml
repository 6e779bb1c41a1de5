name: sumo_dense_3lane
description: >
  Issue 18: dense reactive traffic from SUMO on three lanes (IDM drivers, SL2015 sublane lane changes, about
  20 vehicles per km and lane, desired speeds around 22 m/s). The ego's set speed (30 m/s) is above the flow:
  it follows slower cars, lc_maneuver looks for gaps among vehicles that brake, accelerate and change lanes
  themselves, and the driver changes lanes on the advice. SUMO's drivers see the ego (pushed into SUMO every
  tick) and react to it. The time-gap floor (D40) holds 0.5 s whatever they do.
duration_s: 40.0
dt_s: 0.01
seed: 82
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 3, lane_width_m: 3.7}
ego: {lane: 1, x_m: 0.0, v_mps: 22.0, set_speed_mps: 30.0}
traffic: {engine: sumo, density_veh_per_km_lane: 20, desired_speed_mps: 22.0, speed_dev: 0.1,
          car_following: IDM, lane_change_model: SL2015, ahead_m: 800, behind_m: 300}
driver: {lane_change: on_advice, reaction_s: 0.8, signal_s: 0.5, duration_from_advice: true}
expect:
  no_collision: true
  min_time_gap_s: 0.5         # the floor (D40)
  min_accel_mps2: -8.0        # the emergency bound
