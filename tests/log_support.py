"""The ``messages`` fixture: the log lines of the ``ridecontrol`` logger during a test, as a plain list.

The library reports reuse, recomputation and failures through :mod:`logging`
(the one progress channel); tests read those lines here and may clear the list
between steps.
"""

import logging

import pytest


class _Lines(logging.Handler):
    """A handler that keeps each record's formatted message."""

    def __init__(self) -> None:
        super().__init__(level=logging.INFO)
        self.lines: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.lines.append(record.getMessage())


@pytest.fixture
def messages():
    """Messages logged under ``ridecontrol`` at INFO and above while the test runs."""
    logger = logging.getLogger("ridecontrol")
    handler, level = _Lines(), logger.level
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    yield handler.lines
    logger.removeHandler(handler)
    logger.setLevel(level)
