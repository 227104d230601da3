"""ridecontrol: design, verify and simulate ride control systems of fast vessels.

The default vessel is ``wpc86``, the wave-piercing catamaran of Zhu & Ma (2019),
with two bow T-foils and two transom trim tabs. See ``docs/`` for each capability,
``docs/python-api.md`` for this namespace and ``docs/architecture.md`` for how the
packages are layered.

``import ridecontrol as rc`` gives the entry points of what a user does, each
re-exported from the one subpackage that owns it (``rc.mussv`` is
``ridecontrol.robust.mu.mussv``). This pair, ``ridecontrol.<name>`` and
``ridecontrol.<subpackage>.<name>``, is the one exception to "one import path per
object"; every other public object is exported by its subpackage only.

Vessel (:mod:`ridecontrol.vessel`)
----------------------------------
load_vessel
    A built-in vessel (``"wpc86"``, ``"s175"``) or a vessel file, as a ``Vessel``.
Vessel
    A hydrodynamic dataset with its actuator layout.
VesselAtSpeed
    The vessel at one speed (``Vessel.at(speed)``): RAOs, coefficients, actuators.

Waves (:mod:`ridecontrol.waves`)
--------------------------------
SeaState
    A significant height, modal period and spectrum family.
nato_sea_state
    The NATO sea-state preset of a number 1–8.

Simulation (:mod:`ridecontrol.simulation`)
------------------------------------------
Scenario
    A sea state, speed, heading, duration and seed of one run.
simulate_open_loop
    The vessel's motions in a scenario with no control.
simulate_closed_loop
    The motions with a ride controller flying the actuators.

Design (:mod:`ridecontrol.design`)
----------------------------------
design_case
    The design case of a vessel at one speed in a head sea.
design_mu_controller
    D–K (or D–G–K) μ-synthesis of the ride controller of a design case.
tune_baseline
    The PD/PID baseline tuned on the μ design's weighted objective.
design_mpc
    The MPC ride controller of a design point.

Robust control (:mod:`ridecontrol.robust`, :mod:`ridecontrol.robust.mu`)
------------------------------------------------------------------------
mussv
    Upper and lower bounds of the structured singular value μ.
musyn
    D–K / D–G–K μ-synthesis of a generalised plant.

Studies and report (:mod:`ridecontrol.study`, :mod:`ridecontrol.report`)
------------------------------------------------------------------------
run_paper_case
    The paper's case: every controller flown in one scenario.
run_grid
    The Table-4 grid of sea states and speeds.
robustness_study
    The robustness Monte Carlo over the uncertain coefficients.
write_report
    One self-contained HTML report of a study's output folder.
__version__
    The package version.
"""

from __future__ import annotations

import importlib
from types import MappingProxyType

from .version import __version__

#: Public name -> the subpackage that exports it; read by ``__getattr__`` (PEP 562).
_ENTRY_POINTS = MappingProxyType({
    "load_vessel": "ridecontrol.vessel",
    "Vessel": "ridecontrol.vessel",
    "VesselAtSpeed": "ridecontrol.vessel",
    "SeaState": "ridecontrol.waves",
    "nato_sea_state": "ridecontrol.waves",
    "Scenario": "ridecontrol.simulation",
    "simulate_open_loop": "ridecontrol.simulation",
    "simulate_closed_loop": "ridecontrol.simulation",
    "design_case": "ridecontrol.design",
    "design_mu_controller": "ridecontrol.design",
    "tune_baseline": "ridecontrol.design",
    "design_mpc": "ridecontrol.design",
    "mussv": "ridecontrol.robust.mu",
    "musyn": "ridecontrol.robust",
    "run_paper_case": "ridecontrol.study",
    "run_grid": "ridecontrol.study",
    "robustness_study": "ridecontrol.study",
    "write_report": "ridecontrol.report",
})

__all__ = ["__version__", *_ENTRY_POINTS]


def __getattr__(name: str) -> object:
    """An entry point of :data:`__all__`, imported from its subpackage on first use (PEP 562).

    Importing the package must not load numpy: the command-line tool sets the BLAS
    thread count (one thread; ``ridecontrol.cli.main``) before numpy starts, and
    every ``ridecontrol.*`` import runs this file first. A multi-threaded BLAS is
    slower on ridecontrol's small problems and rounds differently in the MPC.

    Parameters
    ----------
    name : str
        Attribute asked for.

    Returns
    -------
    object
        The object ``name`` of the subpackage that exports it.

    Raises
    ------
    AttributeError
        If ``name`` is not one of the entry points.
    """
    if name not in _ENTRY_POINTS:
        raise AttributeError(f"module 'ridecontrol' has no attribute {name!r}")
    return getattr(importlib.import_module(_ENTRY_POINTS[name]), name)


def __dir__() -> list[str]:
    """The module's names with the lazily imported entry points (so tab completion lists them).

    Returns
    -------
    list of str
        Sorted names of the module's globals and of :data:`__all__`.
    """
    return sorted({*globals(), *__all__})
