name: thesis_event11
description: >
  Thesis section 4.2.6, simulation II (Table 4.2) in closed loop: event E11, vehicle b
  in the left lane ahead of the ego and slower (25 m/s), but faster than vehicle a
  (20 m/s) that the ego (30 m/s, Table 4.2's v_E0) is closing on.  On the system's
  advice the driver changes lane over the advised T and over-steers (steer gain 1.2);
  lc_mpc tracks the plan's look-up reference and ends at v_Ef = v_b behind b.
  Table 4.2 puts b 3 m ahead, which with 4.8 m cars is alongside (E12, wait: D21);
  here b starts 45 m ahead.
duration_s: 12.0
dt_s: 0.01
seed: 42
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 30.0, set_speed_mps: 30.0}
vehicles:
  - {lane: 0, x_m: 110.0, v_mps: 20.0}      # vehicle a
  - {lane: 1, x_m: 45.0, v_mps: 25.0}       # vehicle b (Table 4.2: v_b 25 m/s)
driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, steer_gain: 1.2, duration_from_advice: true}
expect:
  no_collision: true
  first_maneuver_state: S6_DECEL_FOLLOW_B
  lane_changes: 1
  lane_change_min_time_gap_s: 0.45     # lc_mpc's soft h_min (0.5 s, the TIV of section 3.2), 10 % softened
  acc_states: [CRUISE, APPROACH, LANE_CHANGE, APPROACH]   # ends 0.5 s behind b: the transitional law opens the gap (D36, D37)
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.943       # 0.3 g: lc_mpc's bound in a lane change (D31)
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
