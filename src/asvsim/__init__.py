"""asvsim: a headless simulator for autonomous surface vessels."""

__version__ = "0.1.0"
