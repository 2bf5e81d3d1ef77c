"""asvsim.dynamics."""
