"""The paper's case (§6, Fig. 10, Fig. 11): SSN 5, head seas, 41 kn full scale.

Uncontrolled, PD and the μ controller (with the exact allocator), and the μ
controller with the paper's GA + pattern-search allocator, all on the same
seeded sea.
"""

from __future__ import annotations

from dataclasses import dataclass

import xarray as xr

from ..controller import LinearController
from ..simulation.closedloop import ClosedLoopRun, LoopSettings
from ..simulation.scenario import Scenario
from ..vessel.vessel import Vessel
from .evaluation import AllocatorChoice, run_controller, summarise, summary_dataset


@dataclass(frozen=True)
class RunSpec:
    """One run of a comparison: a label, a controller (or None) and an allocator.

    Parameters
    ----------
    label : str
        Run label in tables and plots.
    controller : LinearController or None
        None: uncontrolled.
    allocator : AllocatorChoice
        Allocator of the run.
    """

    label: str
    controller: LinearController | None
    allocator: AllocatorChoice


@dataclass(frozen=True)
class ComparisonResult:
    """Runs of a comparison and their summary.

    Parameters
    ----------
    runs : dict
        Label → ClosedLoopRun.
    summary : xarray.Dataset
        Summary metrics over ``run``.
    """

    runs: dict[str, ClosedLoopRun]
    summary: xr.Dataset


def compare(vessel: Vessel, scenario: Scenario, specs: list[RunSpec], settings: LoopSettings = LoopSettings(),
            start_time: float = 30.0, say=None, plant: str = "memory") -> ComparisonResult:
    """Run each spec on the same sea and summarise.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    scenario : Scenario
        The sea, speed and record.
    specs : list of RunSpec
        What to run.
    settings : LoopSettings
        Loop timing and noise.
    start_time : float
        Statistics ignore samples before this time [s].
    say : callable, optional
        Progress messages.
    plant : str
        Time-domain plant: ``"memory"`` or ``"constant"``.

    Returns
    -------
    ComparisonResult
        Runs and summary.
    """
    runs, rows = {}, {}
    for spec in specs:
        if say is not None:
            say(f"running {spec.label} ({spec.allocator.label if spec.controller else 'actuators idle'})")
        run = run_controller(vessel, scenario, spec.controller, spec.allocator, settings,
                             show_progress=say is not None, plant=plant)
        runs[spec.label] = run
        rows[spec.label] = summarise(run.dataset, start_time)
    attrs = {**scenario.attrs(), "start_time": start_time, "control_dt": settings.control_dt, "plant": plant}
    return ComparisonResult(runs=runs, summary=summary_dataset(rows, attrs))
