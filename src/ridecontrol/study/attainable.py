"""How much of the attainable reduction each controller reaches: controllers against the clairvoyant limit.

On one seeded record, every controller of the study (none, pd, pd-rms, μ, mpc)
flies the same simulator with the same servo and lift model; the clairvoyant
limit of each motion objective is computed for the same record. Each
controller's **share of the attainable reduction** of a figure is
``(none − controller) / (none − limit)``; the bound check compares every
controller's objective value with the limit's on its own objective.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..design.mpc_design import design_mpc
from ..optimal.actuation import OUTPUTS
from ..optimal.clairvoyant import LimitRun, clairvoyant_limit
from ..optimal.objectives import OBJECTIVES, motion_objective, output_records
from ..optimal.qp import QPSolver
from ..progress import log_progress
from ..simulation.closedloop import ClosedLoopRun, LoopSettings
from ..simulation.scenario import Scenario
from ..vessel.vessel import Vessel
from .controllers import DesignPoint, cached_controllers, load_all
from .evaluation import ALLOCATORS, AllocatorChoice, run_controller, summarise

__all__ = ["FIGURES", "STUDY_CONTROLLERS", "AttainableComparison", "attainable_comparison",
           "compare_study_controllers", "comparison_tables", "limit_actuator_records", "limit_solver_table",
           "limits_for_runs"]

logger = logging.getLogger(__name__)

FIGURES: dict[str, tuple[str, str]] = {
    "rms_pitch": ("pitch", "RMS pitch"),
    "rms_heave": ("heave", "RMS heave"),
    "rms_bow_acceleration": ("bow-acc", "RMS bow vertical acceleration"),
    "msi_bow": ("bow-acc", "bow MSI"),
}
"""Summary figure → (the limit objective that bounds it, description)."""


@dataclass(frozen=True)
class AttainableComparison:
    """Controllers and limits on one record.

    Parameters
    ----------
    runs : dict
        Controller label → ClosedLoopRun (``"none"`` included).
    limits : dict
        Objective → LimitRun.
    summary : xarray.Dataset
        ``value(run, figure)`` for controllers and limits, ``share(run, figure)``
        (share of the attainable reduction), ``run_objective(run, objective)`` and
        ``bound_margin(run, objective)`` = controller objective − limit objective (≥ 0 for a bound).
    """

    runs: dict[str, ClosedLoopRun]
    limits: dict[str, LimitRun]
    summary: xr.Dataset


def attainable_comparison(vessel: Vessel, scenario: Scenario, controllers: dict, allocator: AllocatorChoice,
                          solver: QPSolver, *, settings: LoopSettings = LoopSettings(), start_time: float = 30.0,
                          objectives: tuple[str, ...] = tuple(OBJECTIVES)) -> AttainableComparison:
    """Fly every controller and compute every limit on the same record.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    scenario : Scenario
        Sea, speed, record and seed.
    controllers : dict
        Label → controller (LinearController or MpcController); ``"none"`` is added.
    allocator : AllocatorChoice
        Allocator of the linear controllers.
    solver : QPSolver
        QP solver of the limits.
    settings : LoopSettings
        Loop timing and noise (same for all).
    start_time : float
        Statistics ignore samples before this time [s].
    objectives : tuple of str
        Limits to compute (those named in :data:`FIGURES` are needed for the shares).

    Returns
    -------
    AttainableComparison
        Runs, limits and the summary.
    """
    total = 1 + len(controllers) + len(objectives)
    vessel_at_speed = vessel.at(scenario.speed)
    runs = {"none": run_controller(vessel_at_speed, scenario, None, allocator, settings)}
    log_progress(logger, "attainable", 1, total)
    for label, controller in controllers.items():
        logger.info("flying %s", label)
        runs[label] = run_controller(vessel_at_speed, scenario, controller, allocator, settings)
        log_progress(logger, "attainable", len(runs), total)
    limits = {}
    for name in objectives:
        logger.info("limit: %s", name)
        limits[name] = clairvoyant_limit(vessel_at_speed, scenario, name, solver, settings=settings,
                                         start_time=start_time)
        log_progress(logger, "attainable", len(runs) + len(limits), total)
    return AttainableComparison(runs, limits, _summary(runs, limits, start_time))


def limits_for_runs(vessel: Vessel, scenario: Scenario, runs: dict[str, ClosedLoopRun], solver: QPSolver, *,
                    settings: LoopSettings = LoopSettings(), start_time: float = 30.0,
                    objectives: tuple[str, ...] = ("pitch", "heave", "bow-acc"),
                    plant_kind: str = "memory") -> AttainableComparison:
    """Add the limits of the record to runs already flown (e.g. the paper's case) and compare.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    scenario : Scenario
        The runs' scenario.
    runs : dict
        Label → ClosedLoopRun, including ``"none"``.
    solver : QPSolver
        QP solver.
    settings : LoopSettings
        The runs' loop settings.
    start_time : float
        Statistics start [s].
    objectives : tuple of str
        Limits to compute.
    plant_kind : str
        The plant the runs flew (``"memory"`` or ``"constant"``): the limits are solved and replayed on it.

    Returns
    -------
    AttainableComparison
        Runs, limits and the summary.
    """
    vessel_at_speed = vessel.at(scenario.speed)
    limits = {name: clairvoyant_limit(vessel_at_speed, scenario, name, solver, settings=settings,
                                      start_time=start_time, plant_kind=plant_kind) for name in objectives}
    return AttainableComparison(dict(runs), limits, _summary(runs, limits, start_time))


def _summary(runs: dict, limits: dict, start_time: float) -> xr.Dataset:
    """Figures, shares and the bound check as one Dataset."""
    datasets = {label: run.dataset for label, run in runs.items()}
    datasets.update({f"limit-{name}": limit.dataset for name, limit in limits.items()})
    figures = {label: summarise(ds, start_time) for label, ds in datasets.items()}
    labels, names = list(datasets), list(FIGURES)
    value = np.array([[figures[r][f] for f in names] for r in labels])
    none = value[labels.index("none")]
    bound = np.array([figures.get(f"limit-{FIGURES[f][0]}", {}).get(f, np.nan) for f in names])
    share = (none - value) / (none - bound)
    counted = datasets["none"]["time"].values >= start_time
    reference = np.sqrt(np.mean(output_records(datasets["none"])[counted] ** 2, axis=0))
    objs = list(limits)
    goal = {o: motion_objective(o, reference) for o in objs}
    obj = np.array([[goal[o].value(output_records(datasets[r])[counted]) for o in objs] for r in labels])
    qp = np.array([limits[o].solution.objective for o in objs])
    limit_best = np.minimum(qp, np.array([obj[labels.index(f"limit-{o}"), j] for j, o in enumerate(objs)]))
    return xr.Dataset(
        {"value": (("run", "figure"), value), "share": (("run", "figure"), share,
                                                          {"long_name": "(none - run) / (none - limit)"}),
         "run_objective": (("run", "objective"), obj), "limit_qp_objective": ("objective", qp),
         "bound_margin": (("run", "objective"), obj - limit_best[None, :],
                          {"long_name": "run objective - limit objective (QP or replay, the lower); >= 0 for a bound"})},
        coords={"run": labels, "figure": names, "objective": objs}, attrs={"start_time": float(start_time)})


def comparison_tables(result: AttainableComparison) -> list[tuple[str, list[str], list[list[str]]]]:
    """The comparison as printable tables: figures with shares, and the bound check.

    Parameters
    ----------
    result : AttainableComparison
        The comparison.

    Returns
    -------
    list of (title, headers, rows)
        Two tables.
    """
    s = result.summary
    scale = {"rms_pitch": (180.0 / np.pi, "deg"), "rms_heave": (1.0, "m"), "rms_bow_acceleration": (1.0, "m/s^2"),
             "msi_bow": (1.0, "%")}
    headers = ["run"] + [f"{FIGURES[f][1]} [{scale[f][1]}] (share)" for f in s["figure"].values]
    rows = []
    for r in s["run"].values:
        row = [str(r)]
        for f in s["figure"].values:
            v = float(s["value"].sel(run=r, figure=f)) * scale[str(f)][0]
            share = float(s["share"].sel(run=r, figure=f))
            row.append(f"{v:.4g} ({100 * share:.1f} %)")
        rows.append(row)
    bound_headers = ["run"] + [f"J_{o} (margin over limit)" for o in s["objective"].values]
    bound_rows = [[str(r)] + [f"{float(s['run_objective'].sel(run=r, objective=o)):.5g} "
                              f"({float(s['bound_margin'].sel(run=r, objective=o)):+.3g})"
                              for o in s["objective"].values] for r in s["run"].values]
    bound_rows.append(["limit QP"] + [f"{float(v):.5g}" for v in s["limit_qp_objective"].values])
    return [("figures (share of the attainable reduction: (none - run)/(none - limit of that figure))", headers, rows),
            ("bound check: each run's objective J (normalised by the uncontrolled record) and J - J_limit", bound_headers,
             bound_rows)]


STUDY_CONTROLLERS: tuple[str, ...] = ("pd", "pd-rms", "mu")
"""The designed controllers (from the study's design cache) compared with the limit; the MPC is designed beside them."""


def compare_study_controllers(vessel: Vessel, scenario: Scenario, solver: QPSolver, design_cache: str, *,
                              settings: LoopSettings, start_time: float) -> tuple[AttainableComparison, dict]:
    """The study's controllers (none, pd, pd-rms, μ, mpc) against every objective's limit on one record.

    The PD, tuned PD and μ controllers come from (or go into) the design cache
    for the record's speed and sea state; the MPC is designed for the same
    case and control step. All fly with the exact allocator.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    scenario : Scenario
        The seeded record (sea state, speed, duration, dt).
    solver : QPSolver
        Solver of the limit QPs.
    design_cache : str
        Folder of the designed controllers.
    settings : LoopSettings
        Control step and loop options.
    start_time : float
        Samples before this time [s] do not count.

    Returns
    -------
    tuple of (AttainableComparison, dict)
        The comparison, and the controllers flown (label → controller; ``"mpc"``
        keeps its QP solve times in ``solve_seconds``).
    """
    point = DesignPoint(speed=scenario.speed, sea_state=scenario.sea_state)
    controllers = load_all(cached_controllers(vessel, point, STUDY_CONTROLLERS, design_cache))
    controllers["mpc"] = design_mpc(vessel, scenario.speed, scenario.sea_state, dt=scenario.dt, loop=settings)
    result = attainable_comparison(vessel, scenario, controllers, AllocatorChoice(ALLOCATORS["exact"]), solver,
                                   settings=settings, start_time=start_time)
    return result, controllers


def limit_actuator_records(result: AttainableComparison) -> dict[str, xr.Dataset]:
    """The records whose actuator angles are shown beside each other: the pitch limit, μ and the MPC.

    Parameters
    ----------
    result : AttainableComparison
        Controllers and limits on the record.

    Returns
    -------
    dict
        Label → simulation record, the limit first.
    """
    shown = {f"limit ({name})": run.dataset for name, run in result.limits.items() if name == "pitch"}
    shown.update({label: result.runs[label].dataset for label in ("mu", "mpc") if label in result.runs})
    return shown


_REPORTED: tuple[tuple[str, str, float], ...] = (
    ("heave", "RMS heave [m]", 1.0), ("pitch", "RMS pitch [deg]", math.degrees(1.0)),
    ("bow_acceleration", "RMS bow acceleration [m/s^2]", 1.0))


def limit_solver_table(runs: list[LimitRun], start_time: float) -> tuple[list[str], list[list[str]]]:
    """Per solver: time, objective, and the uncontrolled / QP-predicted / replayed RMS figures.

    Parameters
    ----------
    runs : list of LimitRun
        The limit of one record, solved by each solver compared.
    start_time : float
        Samples before this time [s] do not count.

    Returns
    -------
    tuple of (headers, rows)
        One row per solver.
    """
    headers = ["solver", "solve wall [s]", "solve CPU [s]", "iterations", "objective (QP)", "objective (replay)",
               "violations [rad]"]
    headers += [f"{label} none / QP / replay" for _, label, _ in _REPORTED]
    return headers, [_limit_solver_row(run, start_time) for run in runs]


def _limit_solver_row(run: LimitRun, start_time: float) -> list[str]:
    """One solver's row of :func:`limit_solver_table`."""
    counted = run.dataset["time"].values >= start_time
    predicted = np.sqrt(np.mean(run.solution.outputs[counted] ** 2, axis=0))
    replayed = summarise(run.dataset, start_time)
    row = [run.solution.solver, f"{run.solution.seconds:.2f}", f"{run.solution.cpu_seconds:.2f}",
           str(run.solution.iterations), f"{run.solution.objective:.6g}", f"{run.replayed_objective:.6g}",
           f"{replayed['limit_violation']:.3g}"]
    for name, _, factor in _REPORTED:
        i = OUTPUTS.index(name)
        row.append(f"{run.reference_rms[i] * factor:.4g} / {predicted[i] * factor:.4g} / "
                   f"{replayed[f'rms_{name}'] * factor:.4g}")
    return row
