# The road every node shares (lc_perception, lc_maneuver, lc_planner, lc_mpc, lc_acc), and
# where a driver-steered lane change ends. Units and ranges: lc_common/road.py (RoadParams).
# run_highway writes the scenario's road into the run's own copy (<run>/params/road.yaml).
/**:
  ros__parameters:
    road:
      lanes: 2                   # lane 0 = rightmost
      lane_width_m: 3.7          # [m] lane k centred at y = (k + 0.5) w
      lc_lateral_tol_m: 0.3      # [m] a lane change ends (E14) within this of the target lane centre
      merge_horizon_s: 3.0       # [s] a car from the lane beyond a side lane counts in it if over its line within this (D45)
      merge_vy_min_mps: 0.2      # [m/s] ... moving towards it at least this fast
      intent_offset_m: 0.35      # [m] a lane change without the indicator: the centre this far off its lane centre,
      intent_vy_mps: 0.3         # [m/s] ... moving further off at least this fast,
      intent_hold_s: 0.1         # [s] ... for this long (issue 31; 0 m: the indicator alone starts a change)
