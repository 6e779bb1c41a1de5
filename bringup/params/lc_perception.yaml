# lc_perception: tracking. Units and ranges: src/lc_perception/lc_perception/tracker.py
# (TrackerParams). Also reads road.yaml (lanes, lane width).
lc_perception:
  ros__parameters:
    input_sync: exact
    tracker:
      motion_model: ca           # ca (eq. 4.2.2 with the acceleration as a state) | cv (eq. 4.2.2)
      q_long: 0.5                # white-noise jerk intensity along the road [m^2/s^5]
      q_lat: 0.05                # white-noise acceleration across the road [m^2/s^3]
      sigma_pos_m: 0.3           # measurement noise, position [m]
      sigma_vel_mps: 0.2         # measurement noise, speed [m/s]
      sigma_accel0_mps2: 1.0     # initial acceleration uncertainty [m/s^2]
      gate_chi2: 16.0            # Mahalanobis gate, 4 dof
      n_confirm: 3               # hits to confirm a track
      n_delete: 5                # consecutive misses to delete a confirmed track
      lane_hysteresis_m: 0.3     # [m]
      coast_s: 0.1               # a refused/missing list (or odometry) bridged by prediction this long [s]
      max_objects: 64            # detections per frame tracked, the nearest to the ego
