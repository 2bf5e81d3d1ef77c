"""asvsim.viz."""
