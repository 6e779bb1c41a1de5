"""ACC following state machine and longitudinal arbiter (thesis ch. 2.2-2.4)."""
