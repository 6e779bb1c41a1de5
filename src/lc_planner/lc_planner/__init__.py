"""Optimal quintic and obstacle-avoiding sextic lane-change trajectories (thesis ch. 4)."""
