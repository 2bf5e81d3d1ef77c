"""asvsim.vessels."""
