"""Lane-change maneuver decision state machine (thesis ch. 3) - issue 5, not implemented yet."""
