"""The clairvoyant limit of one study record as a work unit: the ``limit`` runs of Table 4 and the Monte Carlo.

For a grid case or a Monte Carlo sample, each motion objective's limit
(:func:`ridecontrol.optimal.clairvoyant.clairvoyant_limit`: one QP over the whole record, replayed
through the simulator) is one work unit that carries data only (:class:`LimitWork`: the scenario, the
vessel, the objective, the loop, the plant — a sample's perturbation included — and the solver's
settings), so it runs in this process, in a local worker process or on a Dask worker. Its summary
holds one run ``limit-<objective>`` with the same metrics as the controllers' runs; the study stores it as
a content-keyed cache entry beside the case's or the sample's (:mod:`ridecontrol.study.cache`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import xarray as xr

from ..optimal.clairvoyant import clairvoyant_limit
from ..optimal.qp import ClarabelSolver, QPSolver
from ..simulation.closedloop import LoopSettings
from ..simulation.scenario import Scenario
from ..vessel.vessel import Vessel
from .evaluation import summarise, summary_dataset
from .perturbation import perturbed_plant, plant_object

__all__ = ["LIMIT_OBJECTIVES", "LimitWork"]

LIMIT_OBJECTIVES: tuple[str, ...] = ("heave", "pitch", "bow-acc")
"""The limits a Table-4 case or a Monte Carlo sample solves with ``--limit``: one per figure of the tables
(bow MSI → ``bow-acc``)."""


@dataclass(frozen=True)
class LimitWork:
    """The work unit of one limit: everything it needs as data, nothing as a path.

    :func:`ridecontrol.study.cache.compute_timed` runs it (here or on a worker); :meth:`inputs` keys its
    cache entry.

    Parameters
    ----------
    case_id : str
        The grid case or Monte Carlo sample it belongs to.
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
    delta : tuple of float, optional
        A Monte Carlo sample's normalised perturbation of A33…B55: the QP and the replay fly that
        sample's vessel (:func:`ridecontrol.study.perturbation.perturbed_plant` of ``plant``), as its
        controllers do; None (default): the nominal vessel.
    uncertainty : float
        Relative size of the box of ``delta`` (0.2 = ±20 %).
    """

    case_id: str
    vessel: Vessel
    scenario: Scenario
    objective: str
    loop: LoopSettings
    start_time: float
    plant: str
    solver: QPSolver = field(default_factory=ClarabelSolver)
    delta: tuple[float, ...] | None = None
    uncertainty: float = 0.0

    @property
    def label(self) -> str:
        """Unit and cache-entry name, e.g. ``ssn5_41.00kn-limit-pitch``."""
        return f"{self.case_id}-limit-{self.objective}"

    def inputs(self) -> dict:
        """Everything that determines the limit's result (the cache key's inputs)."""
        inputs = {"result": "table4-limit", "vessel": self.vessel, "case_id": self.case_id, "scenario": self.scenario,
                  "objective": self.objective, "loop": self.loop, "start_time": self.start_time, "plant": self.plant,
                  "solver": self.solver}
        if self.delta is not None:  # a sample's vessel (the nominal one keeps Table 4's keys)
            inputs.update(result="robustness-limit", delta=list(self.delta), uncertainty=self.uncertainty)
        return inputs

    def compute(self) -> xr.Dataset:
        """Solve and replay the limit, and summarise the replay like a controller's run.

        Returns
        -------
        xarray.Dataset
            Summary over ``run`` = [``limit-<objective>``] with the QP's and the replay's objective in
            its attributes.
        """
        vessel_at_speed = self.vessel.at(self.scenario.speed)
        plant = self.plant if self.delta is None else plant_object(
            *perturbed_plant(vessel_at_speed, self.scenario, self.plant, self.uncertainty, self.delta))
        limit = clairvoyant_limit(vessel_at_speed, self.scenario, self.objective, self.solver, settings=self.loop,
                                  start_time=self.start_time, plant_kind=plant)
        attrs = {"case_id": self.case_id, "limit_objective": self.objective,
                 "limit_qp_objective": float(limit.solution.objective),
                 "limit_replayed_objective": float(limit.replayed_objective)}
        return summary_dataset({f"limit-{self.objective}": summarise(limit.dataset, self.start_time)}, attrs)
