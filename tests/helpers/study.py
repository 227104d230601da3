"""Helpers of the study tests: a design cache seeded with simple controllers (helpers.controllers).

The CLI studies design their controllers by D–K iteration (tens of seconds per
speed); the tests that exercise the study machinery (cluster, interruption,
failures) put simple, known controllers into the content-keyed design cache
instead, through the public :func:`ridecontrol.study.controllers.store_controller`.
"""

from __future__ import annotations

from helpers.controllers import damper
from ridecontrol.study.controllers import DesignPoint, store_controller
from ridecontrol.study.grid import DESIGN_SEA_STATE, GridCase
from ridecontrol.vessel.vessel import load_vessel
from ridecontrol.waves import nato_sea_state

KINDS = ("mu", "pd", "pd-rms")


def seed_design_cache(vessel_file: str, speeds_kn, cache_dir, make=damper) -> None:
    """Store ``make(name)`` as every kind table4/robustness would design at each speed (SSN 5 design sea)."""
    vessel = load_vessel(vessel_file)
    for kn in speeds_kn:
        point = DesignPoint(speed=GridCase(DESIGN_SEA_STATE, float(kn)).speed,
                            sea_state=nato_sea_state(DESIGN_SEA_STATE))
        for i, kind in enumerate(KINDS):
            store_controller(vessel, point, kind, make(f"{kind}-{kn}", 1.0 + 0.5 * i), cache_dir)
