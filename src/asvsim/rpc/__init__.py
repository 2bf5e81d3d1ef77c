"""asvsim.rpc."""
