"""Model-predictive longitudinal control during the driver-steered lane change (thesis ch. 5): core (ROS-free), qp (the QP solvers), node."""
