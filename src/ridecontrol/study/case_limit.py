"""The clairvoyant limit of one study record as a work unit: the ``limit`` runs of Table 4.

For a grid case, each motion objective's limit (:func:`ridecontrol.optimal.clairvoyant.clairvoyant_limit`:
one QP over the whole record, replayed through the simulator) is one work unit that carries data
only (:class:`LimitWork`: the scenario, the vessel, the objective, the loop, the plant and the solver's
settings), so it runs in this process, in a local worker process or on a Dask worker. Its summary
holds one run ``limit-<objective>`` with the same metrics as the controllers' runs; the study stores it as
a content-keyed cache entry beside the case's (:mod:`ridecontrol.study.cache`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import xarray as xr

from ..optimal.clairvoyant import clairvoyant_limit
from ..optimal.qp import ClarabelSolver, QPSolver
from ..simulation.closedloop import LoopSettings
from ..simulation.scenario import Scenario
from ..vessel.vessel import Vessel
from .cache import timed
from .evaluation import summarise, summary_dataset

LIMIT_OBJECTIVES: tuple[str, ...] = ("heave", "pitch", "bow-acc")
"""The limits a Table-4 case solves with ``--limit``: one per figure of the table (bow MSI → ``bow-acc``)."""


@dataclass(frozen=True)
class LimitWork:
    """The work unit of one limit: everything it needs as data, nothing as a path.

    Parameters
    ----------
    case_id : str
        The grid case it belongs to.
    vessel : Vessel
        The vessel with its hydrodynamic data.
    scenario : Scenario
        The case's record (sea, speed, duration, seed, step): the controllers' record.
    objective : str
        Limit objective (``"heave"``, ``"pitch"``, ``"bow-acc"``, ``"blend"``).
    loop : LoopSettings
        Control step and rest angles of the controllers' runs.
    start_time : float
        Statistics ignore samples before this time [s].
    plant : str
        Time-domain plant of the QP and the replay (``"memory"`` or ``"constant"``).
    solver : QPSolver
        QP solver (a frozen dataclass of settings; the solver itself is made on the worker).
    """

    case_id: str
    vessel: Vessel
    scenario: Scenario
    objective: str
    loop: LoopSettings
    start_time: float
    plant: str
    solver: QPSolver = field(default_factory=ClarabelSolver)

    @property
    def label(self) -> str:
        """Unit and cache-entry name, e.g. ``ssn5_41.00kn-limit-pitch``."""
        return f"{self.case_id}-limit-{self.objective}"

    def inputs(self) -> dict:
        """Everything that determines the limit's result (the cache key's inputs)."""
        return {"result": "table4-limit", "vessel": self.vessel, "case_id": self.case_id, "scenario": self.scenario,
                "objective": self.objective, "loop": self.loop, "start_time": self.start_time, "plant": self.plant,
                "solver": self.solver}


def run_limit(work: LimitWork) -> tuple[xr.Dataset, float]:
    """Worker side of a limit: solve and replay it, and summarise the replay like a controller's run.

    Parameters
    ----------
    work : LimitWork
        The limit and its data.

    Returns
    -------
    (xarray.Dataset, float)
        Summary over ``run`` = [``limit-<objective>``] with the QP's and the replay's objective in its
        attributes, and the compute time [s].
    """
    def compute() -> xr.Dataset:
        limit = clairvoyant_limit(work.vessel, work.scenario, work.objective, work.solver, settings=work.loop,
                                  start_time=work.start_time, plant_kind=work.plant)
        attrs = {"case_id": work.case_id, "limit_objective": work.objective,
                 "limit_qp_objective": float(limit.solution.objective),
                 "limit_replayed_objective": float(limit.replayed_objective)}
        return summary_dataset({f"limit-{work.objective}": summarise(limit.dataset, work.start_time)}, attrs)

    return timed(compute)
