"""The Table-4 analogue: a grid of sea states × speeds, run in parallel and resumable.

Each case runs the uncontrolled vessel, the PD baseline and the μ controller
(the controllers designed for the case's speed beforehand, in the parent
process) and writes its summary to ``<outdir>/cases/<case_id>.nc`` atomically;
a case whose file exists is not run again. Cases run in joblib processes, or
on an existing Dask cluster through joblib's Dask backend.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import xarray as xr

from ..constants import KNOT
from ..optimal.mpc_file import load_any_controller
from ..io import write_netcdf
from ..simulation.closedloop import LoopSettings
from ..simulation.scenario import Scenario
from ..vessel.vessel import load_vessel
from ..waves.spectra import nato_sea_state
from .evaluation import AllocatorChoice, run_controller, summarise, summary_dataset


@dataclass(frozen=True)
class GridCase:
    """One cell of the grid: a NATO sea state and a full-scale speed.

    Parameters
    ----------
    sea_state : int
        NATO sea-state number.
    speed_kn : float
        Full-scale speed [kn].
    """

    sea_state: int
    speed_kn: float

    @property
    def case_id(self) -> str:
        """File-name-safe identifier, e.g. ``ssn5_41.00kn``."""
        return f"ssn{self.sea_state}_{self.speed_kn:.2f}kn"

    @property
    def speed(self) -> float:
        """Speed [m/s]."""
        return self.speed_kn * KNOT


PAPER_SPEEDS_KN: tuple[float, ...] = tuple(round(v * math.sqrt(22.0) / KNOT, 2)
                                           for v in (1.952, 2.469, 3.086, 3.704, 4.497))
"""The paper's five model speeds at full scale [kn]: 17.8, 22.51, 28.14, 33.77, 41.0."""

DEFAULT_GRID: tuple[GridCase, ...] = tuple(GridCase(s, v) for s in (3, 4, 5, 6) for v in (PAPER_SPEEDS_KN[2],
                                                                                         PAPER_SPEEDS_KN[4]))
"""Default grid: sea states 3–6 × the paper's speeds 28.14 and 41.0 kn."""


@dataclass(frozen=True)
class GridSettings:
    """What every case of the grid shares.

    Parameters
    ----------
    vessel : str
        Vessel name or file.
    duration, dt : float
        Record length and integration step [s].
    seed : int
        Wave seed (the same sea realisation for every controller of a case).
    start_time : float
        Statistics ignore the start-up before this time [s].
    allocator : AllocatorChoice
        Allocator of the controlled runs.
    loop : LoopSettings
        Control rate and sensing.
    """

    vessel: str = "wpc86"
    duration: float = 1200.0
    dt: float = 0.01
    seed: int = 1
    start_time: float = 30.0
    allocator: AllocatorChoice = field(default_factory=lambda: _default_allocator())
    loop: LoopSettings = LoopSettings()


def _default_allocator() -> AllocatorChoice:
    from ..allocation.exact import ExactAllocator

    return AllocatorChoice(ExactAllocator)


def evaluate_case(case: GridCase, controller_files: dict[str, str], settings: GridSettings) -> xr.Dataset:
    """Run one grid case: uncontrolled, then each controller file, on the same waves.

    Parameters
    ----------
    case : GridCase
        Sea state and speed.
    controller_files : dict
        Run label (e.g. ``"pd"``, ``"mu"``) → controller NetCDF file designed for this speed.
    settings : GridSettings
        Shared settings.

    Returns
    -------
    xarray.Dataset
        Summary over ``run`` (``none`` first), with the case in attributes.
    """
    vessel = load_vessel(settings.vessel)
    sea = nato_sea_state(case.sea_state)
    scenario = Scenario(sea, case.speed, duration=settings.duration, seed=settings.seed, dt=settings.dt)
    rows = {"none": summarise(run_controller(vessel, scenario, None, settings.allocator).dataset,
                              settings.start_time)}
    for label, path in controller_files.items():
        run = run_controller(vessel, scenario, load_any_controller(path), settings.allocator, settings.loop)
        rows[label] = summarise(run.dataset, settings.start_time)
    attrs = {"case_id": case.case_id, "sea_state": case.sea_state, "hs": sea.hs, "tp": sea.tp,
             "speed_kn": case.speed_kn, "speed": case.speed, "duration": settings.duration, "seed": settings.seed,
             "allocator": settings.allocator.label, "start_time": settings.start_time}
    return summary_dataset(rows, attrs)


def _run_and_store(case: GridCase, controller_files: dict[str, str], settings: GridSettings, path: str) -> str:
    write_netcdf(evaluate_case(case, controller_files, settings), path)
    return path


def run_grid(cases: Sequence[GridCase], controllers_for: Callable[[GridCase], dict[str, str]],
             settings: GridSettings, outdir: str | Path, *, n_jobs: int = 2, scheduler: str | None = None,
             show_progress: bool = True) -> xr.Dataset:
    """Run (or resume) a grid of cases and gather their summaries.

    Parameters
    ----------
    cases : sequence of GridCase
        The grid.
    controllers_for : callable
        Case → {run label: controller file}; called in this process before the
        cases are dispatched (so designs are made once per speed, not per worker).
    settings : GridSettings
        Shared settings.
    outdir : path-like
        Study folder; case results go to ``outdir/cases``.
    n_jobs : int
        Worker processes (joblib ``loky`` backend).
    scheduler : str, optional
        Address of an existing Dask scheduler; the cases then run there through
        joblib's Dask backend.
    show_progress : bool
        Progress bar over cases.

    Returns
    -------
    xarray.Dataset
        Summaries over (``case``, ``run``).
    """
    import joblib

    case_dir = Path(outdir) / "cases"
    case_dir.mkdir(parents=True, exist_ok=True)
    todo = [c for c in cases if not (case_dir / f"{c.case_id}.nc").exists()]
    jobs = [joblib.delayed(_run_and_store)(c, controllers_for(c), settings, str(case_dir / f"{c.case_id}.nc"))
            for c in todo]
    bar = _progress(show_progress, len(cases), len(cases) - len(todo))
    if jobs:
        if scheduler:
            from distributed import Client

            with Client(scheduler), joblib.parallel_config(backend="dask"):
                _consume(joblib.Parallel(return_as="generator_unordered")(jobs), bar)
        else:
            _consume(joblib.Parallel(n_jobs=n_jobs, return_as="generator_unordered")(jobs), bar)
    if bar is not None:
        bar.close()
    return gather_cases([case_dir / f"{c.case_id}.nc" for c in cases])


def _consume(results, bar) -> None:
    for _ in results:
        if bar is not None:
            bar.update(1)


def _progress(enabled: bool, total: int, done: int):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=done, desc="cases", unit="case")


def gather_cases(paths: Sequence[Path]) -> xr.Dataset:
    """Concatenate case summaries into one Dataset over ``case``.

    Parameters
    ----------
    paths : sequence of path
        Case files written by :func:`run_grid`.

    Returns
    -------
    xarray.Dataset
        Variables over (``case``, ``run``); case attributes become coordinates.
    """
    parts = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            part = ds.load()
        a = part.attrs
        part = part.expand_dims(case=[a["case_id"]]).assign_coords(
            sea_state=("case", [int(a["sea_state"])]), hs=("case", [float(a["hs"])]),
            tp=("case", [float(a["tp"])]), speed_kn=("case", [float(a["speed_kn"])]))
        parts.append(part)
    out = xr.concat(parts, dim="case", combine_attrs="drop")
    out.attrs = {k: v for k, v in parts[0].attrs.items() if k in ("duration", "seed", "allocator", "start_time")}
    return out
