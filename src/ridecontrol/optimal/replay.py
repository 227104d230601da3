"""Fly a history of commanded angles through the project's closed-loop simulator.

The simulator's loop is controller → allocator → servo → lift of the achieved
angles. A :class:`ScheduleAllocator` answers the allocator's call of each control
step with the next commanded angles of a schedule (whatever the demand), and a
zero-gain controller stands in for the controller, so the schedule meets the
same servo (lag, angle and rate saturation), the same lift curves and the same
plant integration as every other run.
"""

from __future__ import annotations

import control
import numpy as np

from ..actuators.actuator_set import ActuatorSet
from ..allocation.base import AllocationResult, make_result
from ..controller import LinearController
from ..errors import InputError

__all__ = ["ScheduleAllocator", "schedule_controller"]


class ScheduleAllocator:
    """An "allocator" that returns a fixed schedule of commanded angles, one row per call.

    Parameters
    ----------
    actuators : ActuatorSet
        Actuators (for the force, moment and energy of the answer).
    commands : ndarray, shape (N, 3)
        Commanded (fin, flap, tab) of successive control steps [rad].
    """

    def __init__(self, actuators: ActuatorSet, commands: np.ndarray) -> None:
        cmd = np.asarray(commands, dtype=float)
        if cmd.ndim != 2 or cmd.shape[1] != 3 or not np.all(np.isfinite(cmd)):
            raise InputError("commands", f"expected finite angles of shape (N, 3), got {cmd.shape}")
        self.actuators = actuators
        self.commands = cmd
        self.calls = 0

    def allocate(self, demand: tuple[float, float], previous: tuple[float, float, float],
                 dt: float) -> AllocationResult:
        """The next row of the schedule (the demand is ignored).

        Parameters
        ----------
        demand : tuple of 2 float
            Ignored.
        previous : tuple of 3 float
            Previous commanded angles [rad].
        dt : float
            Control step [s].

        Returns
        -------
        AllocationResult
            The scheduled angles (the last row is held once the schedule ends).
        """
        row = self.commands[min(self.calls, len(self.commands) - 1)]
        self.calls += 1
        angles = (float(row[0]), float(row[1]), float(row[2]))
        f, m = self.actuators.force_moment_of(*angles)
        return make_result(self.actuators, f, m, previous, angles, dt, iterations=0, reachable=True)


def schedule_controller(name: str) -> LinearController:
    """A zero-gain controller: the loop's controller slot when an allocator plays a schedule.

    Parameters
    ----------
    name : str
        Run label, the controller's name in the record.

    Returns
    -------
    LinearController
        ``u = 0·y`` of kind ``"limit"``.
    """
    return LinearController(control.ss([], [], [], np.zeros((2, 2))), name=name, kind="limit",
                            metadata={"note": "angles come from a schedule, not from feedback"})
