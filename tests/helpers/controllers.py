"""The simple, known controllers of the tests: one rate damper and one unstable controller."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import control
import numpy as np

from ridecontrol.controller import LinearController

HEAVE_RATE_GAIN = 1e5  # N per m/s
PITCH_RATE_GAIN = 1e7  # N m per rad/s
RATE_FILTER_S = 0.05  # time constant of the first-order roll-off of each derivative


def damper(name: str = "damper", gain: float = 1.0, metadata: Mapping[str, Any] | None = None) -> LinearController:
    """A stable heave/pitch rate damper ``u = -gain k s/(0.05 s + 1) y`` (stabilises the test vessels).

    Parameters
    ----------
    name : str
        The controller's name.
    gain : float
        Factor on both rate gains (1e5 N s/m in heave, 1e7 N m s/rad in pitch).
    metadata : mapping, optional
        Design metadata stored with the controller.

    Returns
    -------
    LinearController
        A 2-state ``pd`` controller.
    """
    s = control.tf("s")
    heave = control.tf(-gain * HEAVE_RATE_GAIN * s / (RATE_FILTER_S * s + 1))
    pitch = control.tf(-gain * PITCH_RATE_GAIN * s / (RATE_FILTER_S * s + 1))
    return LinearController(control.ss(control.append(heave, pitch)), name, "pd", dict(metadata or {}))


def unstable(name: str, gain: float = 1.0) -> LinearController:
    """A controller with an unstable internal pole (+1 1/s) barely coupled to the loop: the closed loop is unstable.

    Parameters
    ----------
    name : str
        The controller's name.
    gain : float
        Ignored (the same signature as :func:`damper`, so either can seed a design cache).

    Returns
    -------
    LinearController
        A 1-state ``pd`` controller.
    """
    a = np.array([[1.0]])
    b = np.array([[1e-9, 0.0]])
    c = np.array([[1e-9], [0.0]])
    return LinearController(control.ss(a, b, c, np.zeros((2, 2))), name, "pd")
