name: thesis_event3
description: >
  Thesis section 4.2.6, simulation I (Table 4.1) in closed loop: event E3, vehicle b
  in the left lane behind the ego and faster (28 m/s), within v_T of the set speed.
  The ego follows a slow vehicle a at 25 m/s (Table 4.1's v_E0); on the system's advice
  the driver changes lane over the advised T and over-steers (steer gain 1.2: 20 %
  faster laterally than planned); lc_mpc tracks the plan's look-up reference
  (section 5.2) and ends at v_Ef = v_b, leading b.  Traffic does not react: b, faster
  than the set speed, would catch up once the ego cruises at v_des after the change,
  so the run ends 10 s in.  Table 4.1 puts b 17 m behind; here it starts 30 m
  behind, so that TIV > 0.5 s still holds when the driver begins (section 3.2).
duration_s: 10.0
dt_s: 0.01
seed: 41
profile: thesis              # section 3.2 and the thesis's bounds (bringup/params/profiles.yaml); --profile regulation: expect_under
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 25.0, set_speed_mps: 26.0, time_gap_s: 1.5}
vehicles:
  - {lane: 0, x_m: 42.3, v_mps: 25.0}       # vehicle a, 37.5 m bumper gap = 1.5 s at 25 m/s
  - {lane: 1, x_m: -30.0, v_mps: 28.0}      # vehicle b (Table 4.1: v_b 28 m/s)
driver: {lane_change: on_advice, reaction_s: 0.5, signal_s: 0.5, steer_gain: 1.2, duration_from_advice: true}
expect:
  no_collision: true
  first_maneuver_state: S3_ACCEL_LEAD_B
  acc_states: [CRUISE, APPROACH, FOLLOW, LANE_CHANGE, CRUISE]
  lane_changes: 1
  lane_change_min_time_gap_s: 0.45     # lc_mpc's soft h_min (0.5 s, the TIV of section 3.2), 10 % softened
  min_ttc_s: 1.5              # lc_acc's emergency TTC: no emergency braking needed
  min_time_gap_s: 0.5         # the TIV lc_maneuver plans with (lc_mpc's h_min, D31)
  max_accel_mps2: 2.943       # 0.3 g: lc_mpc's bound in a lane change (D31)
  min_accel_mps2: -3.5        # ISO 15622
  max_jerk_mps3: 5.1          # lc_mpc's 5 m/s^3 (|dF| <= m j dT, D31) + the drag term alpha a / m
expect_under:
  regulation:                 # --profile regulation (issue 29): b would be 17 m behind at the marking crossing,
    no_collision: true        # R79's S_rear is 27.5 m: no change is advised, the ego keeps following a
    first_maneuver_state: S2_WAIT
    acc_states: [CRUISE, APPROACH, FOLLOW]
    lane_changes: 0
    r79_violations: 0
    final_lane: 0
    min_time_gap_s: 1.4       # following a at its 1.5 s
