name: unsafe_signal
description: >
  The driver signals and steers into an unsafe gap without waiting for the advice. The
  ego cruises at 25 m/s; in the left lane vehicle b drives just ahead at 23 m/s (a
  bumper gap of 6 m, TIV 0.25 s, when the driver signals at 2 s); the driver signals
  left and changes lane anyway.
  lc_maneuver answers ERROR (unsafe gap on the signalled side) and plans nothing, so
  lc_mpc has no reference and lc_acc's fallback is in charge during the change: it
  treats b as the target lane's lead and brakes, so the ego ends behind b without
  touching it.
duration_s: 14.0
dt_s: 0.01
seed: 71
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 25.0}
vehicles:
  - {lane: 1, x_m: 15.0, v_mps: 23.0}       # vehicle b
driver: {lane_change: at_time, at_s: 2.0, direction: left, duration_s: 5.0, signal_s: 0.5,
         abort_on_advice: false}   # this driver ignores the advice, the steer-back included (D41)
expect:
  no_collision: true
  final_lane: 1
  lane_changes: 1
  acc_states: [CRUISE, LANE_CHANGE, APPROACH]   # b inside d_set+ at E14 (D36): the transitional law opens the gap
  first_maneuver_state: S1_NORMAL_LC
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.0         # ISO 15622
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.0          # lc_acc's bound at low speed (ISO 15622: 2.5 above 20 m/s)
