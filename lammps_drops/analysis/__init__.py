"""Trajectory analysis (MDAnalysis), results files and figures."""
from .trajectory import Frame, TrajectoryError, frames, open_universe

__all__ = ["Frame", "TrajectoryError", "frames", "open_universe"]
