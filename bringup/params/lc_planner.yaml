# lc_planner: trajectories (thesis ch. 4). Units and ranges:
# src/lc_planner/lc_planner/session.py (PlannerParams). Also reads road.yaml and
# vehicle.yaml (the ego's size).
lc_planner:
  ros__parameters:
    input_sync: exact
    a_acc_mps2: 2.94             # eq. 4.2.36, 0.3 g
    a_dec_mps2: -2.94
    margin_m: 0.2                # added to each circle radius [m]
    sigma_k: 2.0                 # radius grows by this many predicted standard deviations
    samples: 201
