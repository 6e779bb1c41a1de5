# lc_acc: ACC following state machine and longitudinal arbiter.
# Units and ranges: src/lc_acc/lc_acc/core.py (AccParams) and node.py. Also reads road.yaml and
# vehicle.yaml. Bringup sets tick_s (lc_sim's) and acc.time_gap_s (the scenario's ego.time_gap_s).
lc_acc:
  ros__parameters:
    objects_topic: /perception/objects  # tracked objects from lc_perception (vehicle a from its roles)
    use_maneuver: true                  # synchronise on /maneuver/advice (v_Ef of an advised change)
    use_mpc: true                       # synchronise on /mpc/cmd and forward it in LANE_CHANGE (run_highway --no-mpc: false)
    mpc_wait_s: 0.03                    # latest mode: wait for lc_mpc's answer to the same object list [s]
    acc:
      time_gap_s: 1.5              # h of eq. 2.2.4 [s], one of the options below
      time_gap_options_s: [1.0, 1.5, 2.2]
      ctg_lambda: 0.4              # lambda of eq. 2.2.7 [1/s]
      cruise_omega: 0.5            # cruise PI bandwidth [rad/s]
      approach_omega: 0.3          # transitional controller bandwidth [rad/s]
      d_max_time_s: 3.0            # T of d_max = T v [s] (Table 2.2)
      d_tol_m: 10.0                # d_tol [m] (section 2.3)
      v_tol_mps: 0.4               # V_tol [m/s] (section 2.3)
      a_max_mps2: 2.0              # ISO 15622
      a_min_mps2: -3.5             # ISO 15622
      jerk_high_speed_mps3: 2.5    # ISO 15622, above 20 m/s
      jerk_low_speed_mps3: 5.0     # ISO 15622, below 5 m/s
      emergency_ttc_s: 1.5
      emergency_a_min_mps2: -8.0
      mpc_timeout_periods: 2
      lc_time_gap_s: 0.8           # time gap of the fallback during a lane change [s]
      envelope_a_max_mps2: 3.0     # safety envelope: no command of any source asks more [m/s^2] (lc_mpc: 2.94)
      envelope_jerk_mps3: 10.0     # a forwarded /mpc/cmd stepping more than this is refused [m/s^3] (lc_mpc: 5)
      governor_gain_per_s: 1.7     # lc_mpc's acceleration <= this x (max(v_des, v_Ef) - v): never above the set speed (D39) [1/s]
      governor_follower_ttc_s: 4.0 # ... the cap rises to a faster follower's speed closing within this TTC [s]
      governor_cap_rate_mps2: 2.0  # ... and moves at most this fast [m/s^2]
      governor_jerk_mps3: 5.0      # the governor's bound falls at most this fast (lc_mpc's jerk bound) [m/s^3]
      floor_time_gap_s: 0.5        # time-gap floor below every source, eq. 2.2.7 at this h, down to the emergency bound (D40) [s]
      drift_vy_mps: 0.3            # issue 31: moving toward the next lane this fast, its lead is in the floor's path (0 = off) [m/s]
      drift_comfort_only: false    # D49: true = that lead is braked for only down to the comfort bound (class 5's rule); false = the emergency bound
      advised_brake_bound: true    # D51: while a change is advised, approach/follow brake at most 1.8 m/s^2 where that keeps 0.6 s to the lead (thesis: false)
      floor_jerk_mps3: 25.0        # build-up of braking beyond the comfort bound when the floor needs it [m/s^3]
      release_jerk_mps3: 25.0      # D54: braking beyond the comfort bound is released this fast, up to it (0 = the comfort jerk) [m/s^3]
      floor_lambda_per_s: 1.0      # lambda of the floor's law [1/s]
      floor_margin_s: 0.05         # the floor's law aims this far above the floor (its braking builds up above it) [s]
      cut_in_horizon_s: 1.0        # a vehicle whose body is (or within this time, at its lateral speed, will be) in the ego's lane is a lead (D43) [s]
      cut_in_overlap_m: 0.3        # ... by at least this much of its width [m]
      pass_alongside: true         # D48: a car beside the path that braking cannot stay behind and driving on clears sooner is passed, not a lead
      degraded_hold_s: 1.0         # bad/missing objects or driver input: hold (never accelerate) this long [s]
      degraded_a_mps2: -1.0        # ... then brake this gently [m/s^2]; without odometry the command decays to it
      degraded_speed_fraction: 0.8 # ... down to this fraction of the speed when the data went bad, then hold
      resistance_observer_s: 0.0   # 0 = off: lc_sim's plant is eq. 2.1.1 with vehicle.yaml; run_stack sets 0.3 s
      resistance_max_n: 6000.0     # bound of the resistance estimate [N]
      resistance_rate_mps3: 0.5    # the estimate moves the acceleration at most this per second [m/s^3]
