"""asvsim.sensors."""
