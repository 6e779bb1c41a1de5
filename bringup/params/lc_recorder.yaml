# lc_recorder: rosbag2/MCAP recorder. Bringup sets bag_dir and topics.
lc_recorder:
  ros__parameters:
    exclude: /parameter_events
    discovery_period_s: 0.05     # [s] wall clock
