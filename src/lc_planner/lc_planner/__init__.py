"""Quintic/sextic lane-change trajectory generation (thesis ch. 4) - issue 6, not implemented yet."""
