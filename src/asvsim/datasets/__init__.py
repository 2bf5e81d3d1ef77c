"""asvsim.datasets."""
