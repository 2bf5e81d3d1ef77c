"""asvsim.planning."""
