"""Virtual sea trials: speed, turning circle, zig-zag and free runs (IMO MSC.137(76) terms)."""

from .common import Track, helm_commands
from .manoeuvres import free_run, speed_trial, turning_circle, zigzag
from .plot import plot_tracks

__all__ = ["Track", "free_run", "helm_commands", "plot_tracks", "speed_trial", "turning_circle", "zigzag"]
