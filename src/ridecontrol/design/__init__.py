"""PD and PID baseline controllers and their tuning on the μ design's weighted objective."""

from .pid import pid_controller, pid_statespace
from .tuning import BaselineTuning, nominal_objective, tune_baseline

__all__ = ["BaselineTuning", "nominal_objective", "pid_controller", "pid_statespace", "tune_baseline"]
