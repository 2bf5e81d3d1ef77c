"""asvsim.world."""
