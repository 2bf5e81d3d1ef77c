"""asvsim.trials."""
