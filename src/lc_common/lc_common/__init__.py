"""Shared plumbing of the lc_* nodes: validated parameters, object clouds, node base."""
