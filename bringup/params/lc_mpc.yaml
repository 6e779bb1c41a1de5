# lc_mpc: MPC longitudinal control during the lane change (thesis ch. 5). Units and
# ranges: src/lc_mpc/lc_mpc/core.py (MpcParams). Also reads road.yaml and vehicle.yaml.
# Bringup sets mpc.tick_s to lc_sim's tick_s.
lc_mpc:
  ros__parameters:
    mpc:
      np_steps: 50               # prediction horizon Np
      nc_steps: 10               # control horizon Nc
      q_track: 1.0               # Q [1/m^2]
      r_du: 1.0e-6               # R_du [1/N^2]
      r_u: 1.0e-9                # R_u [1/N^2]
      f_min_n: -10000.0          # eq. 5.2.1
      f_max_n: 10000.0
      df_max_n: 3000.0           # per step, eq. 5.2.1
      jerk_max_mps3: 5.0         # and |dF| <= m * 5 m/s^3 * dT (ISO 15622 low-speed bound; 2.5 cannot settle E3: D31)
      v_min_mps: 0.0
      v_max_mps: 40.0
      h_min_s: 0.6               # soft time gap to the leads [s]: above lc_acc's floor (0.5 s + its 0.05 s margin), so the plan never sits where the floor brakes (D50; thesis: 0.5, section 3.2's TIV, D31)
      slack_weight: 10000.0
      solver: daqp               # daqp: dual active set, exact, p99 < 0.1 ms; osqp: ADMM to eps (docs/mpc.md)
      eps: 0.001                 # OSQP's eps_abs = eps_rel (solver: osqp only)
      time_limit_s: 0.0          # no wall-clock limit in lock-step (reproducible); run_highway --realtime sets 0.02
      a_min_mps2: -2.0           # deceleration bound of the moves: R171 6.2.4.3 (the thesis's 0.3 g, D31: profiles.yaml)
      a_max_mps2: 2.94           # the planner's 0.3 g (D31)
      brake_margin_mps2: 2.0     # D50: each lead's gap also holds (v - v_lead)^2 / (2 * 2 m/s^2): R171's 2 m/s^2 suffices (thesis: 0)
    lookup:
      pace_min: 1.0              # x_ref never slower than the plan's pace: a slow driver does not slow the ego (D35)
    settle:                      # after the lateral end, keep control until on the plan's end state (D32)
      pos_tol_m: 0.5
      speed_tol_mps: 0.3
      timeout_s: 1.0
