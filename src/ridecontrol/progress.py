"""The package's one progress channel: the standard ``logging`` tree under ``"ridecontrol"``.

Library modules log with ``logging.getLogger(__name__)`` and never print. Messages
are ordinary records (INFO for what a user wants to follow, DEBUG for detail).
Progress through a long loop is a DEBUG record carrying a :class:`Progress` in its
``progress`` attribute, sent by :func:`log_progress`; the command-line tool turns
those into tqdm bars and everything else into lines on stderr (``-v``/``-q`` set the
level). A library user sees nothing unless they configure logging, e.g.
``logging.basicConfig(level=logging.INFO)``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

__all__ = ["RECORDS_PER_TASK", "ROOT_LOGGER", "Progress", "log_progress", "progress_stride"]

ROOT_LOGGER = "ridecontrol"


@dataclass(frozen=True)
class Progress:
    """How far a long task is.

    Parameters
    ----------
    task : str
        What is being done, e.g. ``"simulate wpc86 SSN 5"``; one bar per task.
    done : int
        Steps finished so far.
    total : int
        Steps in the whole task.
    """

    task: str
    done: int
    total: int


def log_progress(logger: logging.Logger, task: str, done: int, total: int) -> None:
    """Report that ``done`` of ``total`` steps of ``task`` are finished.

    Parameters
    ----------
    logger : logging.Logger
        The calling module's logger (``logging.getLogger(__name__)``).
    task : str
        Name of the task; records with the same name update the same bar.
    done : int
        Steps finished so far (0 ≤ done ≤ total).
    total : int
        Steps in the whole task.
    """
    if logger.isEnabledFor(logging.DEBUG):
        logger.debug("%s: %d/%d", task, done, total, extra={"progress": Progress(task, done, total)})


RECORDS_PER_TASK: int = 100
"""About how many progress records a long loop sends (enough for a smooth bar, cheap to log)."""


def progress_stride(total: int, records: int = RECORDS_PER_TASK) -> int:
    """Every how many steps of a ``total``-step loop to call :func:`log_progress`.

    Parameters
    ----------
    total : int
        Steps in the whole loop.
    records : int
        Most records wanted (the last step is reported as well).

    Returns
    -------
    int
        The stride, at least 1.
    """
    return max(1, -(-int(total) // max(1, int(records))))
