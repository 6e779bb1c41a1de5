"""OSQP model-predictive longitudinal control during the lane change (thesis ch. 5) - issue 7, not implemented yet."""
