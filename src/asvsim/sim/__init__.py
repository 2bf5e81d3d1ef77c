"""asvsim.sim."""
