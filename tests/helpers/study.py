"""Helpers of the study tests: simple controllers and a design cache seeded with them.

The CLI studies design their controllers by D–K iteration (tens of seconds per
speed); the tests that exercise the study machinery (cluster, interruption,
failures) put simple, known controllers into the content-keyed design cache
instead, through the public :func:`ridecontrol.study.controllers.store_controller`.
"""

from __future__ import annotations

import control
import numpy as np

from ridecontrol.cli.study import DESIGN_SEA_STATE
from ridecontrol.controller import LinearController
from ridecontrol.study.controllers import DesignPoint, store_controller
from ridecontrol.study.grid import GridCase
from ridecontrol.vessel.vessel import load_vessel
from ridecontrol.waves import nato_sea_state

KINDS = ("mu", "pd", "pd-rms")


def damper(name: str, gain: float = 1.0) -> LinearController:
    """A stable heave/pitch rate damper (stabilises the synthetic vessel)."""
    s = control.tf("s")
    k = control.append(control.tf(-gain * 1e5 * s / (0.05 * s + 1)), control.tf(-gain * 1e7 * s / (0.05 * s + 1)))
    return LinearController(control.ss(k), name, "pd")


def unstable(name: str, gain: float = 1.0) -> LinearController:
    """A controller with an unstable internal pole (+1 1/s) barely coupled to the loop: the closed loop is unstable.

    ``gain`` is ignored (same signature as :func:`damper`).
    """
    a = np.array([[1.0]])
    b = np.array([[1e-9, 0.0]])
    c = np.array([[1e-9], [0.0]])
    return LinearController(control.ss(a, b, c, np.zeros((2, 2))), name, "pd")


def seed_design_cache(vessel_file: str, speeds_kn, cache_dir, make=damper) -> None:
    """Store ``make(name)`` as every kind table4/robustness would design at each speed (SSN 5 design sea)."""
    vessel = load_vessel(vessel_file)
    for kn in speeds_kn:
        point = DesignPoint(speed=GridCase(DESIGN_SEA_STATE, float(kn)).speed,
                            sea_state=nato_sea_state(DESIGN_SEA_STATE))
        for i, kind in enumerate(KINDS):
            store_controller(vessel, point, kind, make(f"{kind}-{kn}", 1.0 + 0.5 * i), cache_dir)
