# lc_mpc: MPC longitudinal control during the lane change (thesis ch. 5). Units and
# ranges: src/lc_mpc/lc_mpc/core.py (MpcParams). Bringup sets mpc.dt_s to lc_sim's tick_s.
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
      v_min_mps: 0.0
      v_max_mps: 40.0
      h_min_s: 0.8               # soft time gap to the leads [s]
      slack_weight: 10000.0
      eps: 0.001
      time_limit_s: 0.02
