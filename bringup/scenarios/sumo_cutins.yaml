name: sumo_cutins
description: >
  Issue 18: assertive lane changers. Three lanes of SUMO traffic whose drivers change lanes eagerly for speed
  (lcSpeedGain 10) and accept small gaps (lcAssertive 5), hardly making room (lcCooperative 0.2), with spread
  desired speeds (27 m/s +- 15 %). SL2015 sublane changes are continuous, so a cut-in looks like one to the
  sensor: the car drifts over the line. The ego (24 m/s, set 30 m/s, lane 1) follows, is cut in on, and changes
  lanes on the advice; the time-gap floor (D40) answers cut-ins that leave less than 0.5 s.
duration_s: 45.0
dt_s: 0.01
seed: 85
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 3, lane_width_m: 3.7}
ego: {lane: 1, x_m: 0.0, v_mps: 24.0, set_speed_mps: 30.0}
traffic: {engine: sumo, density_veh_per_km_lane: 15, desired_speed_mps: 27.0, speed_dev: 0.15, lc_assertive: 5.0,
          lc_speed_gain: 10.0, lc_cooperative: 0.2, car_following: IDM, lane_change_model: SL2015,
          ahead_m: 800, behind_m: 300}
driver: {lane_change: on_advice, reaction_s: 0.8, signal_s: 0.5, duration_from_advice: true}
expect:
  no_collision: true
  min_time_gap_s: 0.5         # the floor (D40)
  min_accel_mps2: -8.0        # the emergency bound
