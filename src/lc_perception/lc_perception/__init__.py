"""Object tracking with Kalman filters, lane assignment, lead/adjacent roles and prediction (thesis 4.2.1)."""
