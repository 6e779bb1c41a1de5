"""Model-predictive longitudinal control during the driver-steered lane change (thesis ch. 5).

core (ROS-free: model, reference, hand-back), qp (the QP solvers), node (topics).
"""
