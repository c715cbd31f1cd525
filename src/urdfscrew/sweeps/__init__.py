"""Sweeps: singularities along a path, located and refined between samples.

Modules: ``paths`` (samples of poses, actuator values or q), ``sweeping`` (:func:`sweep`: the
batched run in chunks), ``events`` (flags, dips and folds located between samples).
"""

from .events import SweepEvent
from .paths import Path, linear_path, read_trajectory
from .sweeping import SweepResult, sweep

__all__ = ["Path", "SweepEvent", "SweepResult", "linear_path", "read_trajectory", "sweep"]
