"""asvsim.envs."""
