"""Bringup of the lc_* graph: launcher, rosbag2/MCAP recorder, summary and report."""
