# lc_maneuver: lane-change decision (thesis ch. 3). Units and ranges:
# src/lc_maneuver/lc_maneuver/fsm.py (ManeuverParams) and node.py. Also reads road.yaml and
# vehicle.yaml (the road and the ego's size).
lc_maneuver:
  ros__parameters:
    input_sync: exact
    advise_after_s: 0.3          # [s] hysteresis: advise after the change held this long
    withdraw_after_s: 0.3        # [s] withdraw after no change held this long
    maneuver:
      ttc_min_s: 1.0             # section 3.2
      tiv_min_s: 0.5             # section 3.2
      v_t_mps: 3.0               # v_T of E3 [m/s]
      d_max_time_s: 3.0          # E15: e_i < T v_E
      margin_m: 2.0              # margin on the end-gap window of d [m]
      a_lat_max_mps2: 1.5        # A_max of T* (eq. 4.1.34): R171 6.2.3 (the thesis's 0.2 g: profiles.yaml)
      a_acc_mps2: 2.94           # plan check, 0.3 g
      a_dec_mps2: -2.0           # R171 6.2.4.3: 2 m/s^2 during a change (the thesis's 0.3 g: profiles.yaml)
      allow_right: true
      check_plan: true
      abort_tiv_s: 1.0           # during a change: a vehicle entering the target lane within this time gap -> abort (D41) [s]
      prediction: tracked        # neighbours over the change: tracked (constant acceleration + covariance) | constant_speed (section 3.3)
      sigma_k: 1.0               # tracked: end gaps keep this many predicted position standard deviations
      a_pred_max_mps2: 4.0       # tracked: |acceleration| predicted at most this [m/s^2]
      entry_margin_m: 2.0        # regulation: first advised only with 2 m more than R79 / R171 / RSS need; held without it (D53) [m]
      driver_lc_min_s: 2.5       # regulation: the driver's lateral move, whatever T is advised: 2.5 s ... (D52)
      driver_lc_max_s: 7.5       # ... to 7.5 s [s]
      profile: regulation        # thesis: section 3.2 alone | regulation: + UN R79 / R171 (profiles.yaml, docs/regulation.md)
