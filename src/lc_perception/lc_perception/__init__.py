"""Object tracking, lane assignment and role selection (thesis 4.2.1) - issue 4, not implemented yet."""
