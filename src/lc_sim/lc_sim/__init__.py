"""Simulated highway plant: ego models of thesis ch. 2.1, traffic, driver model, sensor, lock-step clock."""
