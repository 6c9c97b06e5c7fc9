"""Run artifacts every trainer shares: checkpoint files and learning-curve files."""

from hiprl.artifacts.checkpoint import CheckpointError, read_checkpoint, save_checkpoint
from hiprl.artifacts.curves import CurveWriter, ExperimentLogger

__all__ = ["CheckpointError", "CurveWriter", "ExperimentLogger", "read_checkpoint", "save_checkpoint"]
