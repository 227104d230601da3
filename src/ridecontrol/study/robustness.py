"""Robustness Monte Carlo over the coefficient box (issue 5 item 4).

Each sample is a vessel whose eight coefficients A33…B55 are perturbed inside
the ±p box (paper §4); the controllers, designed on the nominal model, fly it
in the same seeded sea. Reductions are taken against the *same perturbed*
vessel uncontrolled. Extra named points (e.g. the worst case found by μ
analysis) are run the same way.

Each sample is a work unit that carries data (:class:`SampleWork`: δ, the
vessel's data, the controllers' matrices, the settings) and runs in this
process, in local worker processes or on a Dask cluster
(:mod:`ridecontrol.study.parallel`). With a cache folder, each finished sample
is stored as a content-keyed entry (:mod:`ridecontrol.study.cache`), so an
interrupted or partly failed study run again computes only the missing samples.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import IncompleteRunError, UnstableSystemError
from ..simulation.closedloop import LoopSettings
from ..simulation.scenario import Scenario, design_coefficients, memory_plant
from ..uncertainty.lft import COEFFICIENT_NAMES, N_DELTA, parameter_box
from ..vessel.vessel import Vessel, load_vessel
from .cache import RESULT_FORMAT_VERSION, Entry, digest, find_entries, options_of, prepare_folder, timed, unit_inputs
from .evaluation import AllocatorChoice, reduction, run_controller, summarise
from .controllers import DesignPoint, cached_controllers
from .grid import STUDY_RUNS, ControllerSource, as_controller
from .parallel import UnitController, WorkUnit, built_controllers, controller_data, run_units
from .worst_case import worst_case_delta

logger = logging.getLogger(__name__)

METRICS: dict[str, str] = {"rms_heave": "m", "rms_pitch": "rad", "msi_bow": "%", "driving_energy": "J",
                           "limit_violation": "rad"}
"""Metrics kept per sample and run, with units."""

REDUCTIONS: tuple[tuple[str, str, str], ...] = (("heave", "rms_heave", "heave_reduction"),
                                                ("pitch", "rms_pitch", "pitch_reduction"),
                                                ("bow MSI", "msi_bow", "msi_reduction"))
"""(row label, metric, reduction variable) of each reduction the study reports."""


@dataclass(frozen=True)
class RobustnessSettings:
    """Settings of a Monte Carlo study.

    Parameters
    ----------
    vessel : str
        Vessel name or file.
    scenario : Scenario
        Sea, speed, record, seed (the same waves for every sample).
    uncertainty : float
        Relative size of the box (0.2 = ±20 %).
    allocator : AllocatorChoice
        Allocator of the controlled runs.
    loop : LoopSettings
        Control rate and sensing.
    start_time : float
        Statistics ignore samples before this time [s].
    plant : str
        ``"memory"``: the fluid-memory plant refitted on the data with A_kj(ω), B_kj(ω)
        scaled by the sample's factors at every frequency; ``"constant"``: paper eq. 5
        with the perturbed constant coefficients.
    """

    vessel: str
    scenario: Scenario
    uncertainty: float
    allocator: AllocatorChoice
    loop: LoopSettings = LoopSettings()
    start_time: float = 30.0
    plant: str = "memory"


def evaluate_sample(delta: np.ndarray, controllers: Mapping[str, ControllerSource], settings: RobustnessSettings,
                    vessel: Vessel | None = None) -> dict:
    """Run one perturbed vessel uncontrolled and with each controller.

    Parameters
    ----------
    delta : ndarray, shape (8,)
        Normalised perturbation (|δ_i| ≤ 1 inside the box).
    controllers : mapping
        Run label → controller (or its file).
    settings : RobustnessSettings
        Shared settings.
    vessel : Vessel, optional
        The vessel's data; default: loaded from ``settings.vessel``.

    Returns
    -------
    dict
        ``{"stable": {label: bool}, "summary": {label: metrics or None}}``.
    """
    vessel = vessel or load_vessel(settings.vessel)
    nominal = design_coefficients(vessel, settings.scenario)
    true = parameter_box(nominal, settings.uncertainty).coefficients(delta)
    plant, true = perturbed_plant(vessel, settings, nominal, true)
    out = {"stable": {"none": True}, "summary": {}}
    ds = run_controller(vessel, settings.scenario, None, settings.allocator, settings.loop, true, nominal,
                        plant=plant).dataset
    out["summary"]["none"] = summarise(ds, settings.start_time)
    for label, source in controllers.items():
        try:
            run = run_controller(vessel, settings.scenario, as_controller(source), settings.allocator, settings.loop,
                                 true, nominal, plant=plant)
        except UnstableSystemError:
            out["stable"][label], out["summary"][label] = False, None
            continue
        summary = summarise(run.dataset, settings.start_time)
        # A linear loop's stability is checked before it flies; the MPC's (nonlinear) loop is judged by its record.
        out["stable"][label] = bool(np.all(np.isfinite(list(summary.values()))))
        out["summary"][label] = summary if out["stable"][label] else None
    return out


def perturbed_plant(vessel, settings: RobustnessSettings, nominal, true):
    """The plant of a sample: (``"constant"``, perturbed coefficients) or (memory plant, None).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    settings : RobustnessSettings
        Settings (plant kind, speed).
    nominal, true : HeavePitchCoefficients
        Nominal and perturbed constant coefficients; their ratio (1 + p δ) scales the hull's
        A_kj(ω), B_kj(ω) at every frequency (the foils' lift is not perturbed).

    Returns
    -------
    tuple
        ``(plant, true_coefficients)`` for :func:`ridecontrol.study.evaluation.run_controller`.
    """
    if settings.plant == "constant":
        return "constant", true
    with np.errstate(divide="ignore", invalid="ignore"):
        scale_a = np.where(nominal.added_mass != 0, true.added_mass / nominal.added_mass, 1.0)
        scale_b = np.where(nominal.damping != 0, true.damping / nominal.damping, 1.0)
    return memory_plant(vessel, settings.scenario.speed, scale_a, scale_b), None


def sample_dataset(label: str, delta: np.ndarray, result: dict) -> xr.Dataset:
    """One sample's outcome as a Dataset over ``run`` (a cache entry, and a row of :func:`monte_carlo`).

    Parameters
    ----------
    label : str
        Sample name.
    delta : ndarray, shape (8,)
        Its perturbation.
    result : dict
        From :func:`evaluate_sample`.

    Returns
    -------
    xarray.Dataset
        ``stable`` and the :data:`METRICS` over ``run`` (NaN where unstable), ``delta`` over ``coefficient``.
    """
    runs = list(result["stable"])
    data = {m: ("run", [np.nan if result["summary"][r] is None else result["summary"][r][m] for r in runs],
                {"units": u}) for m, u in METRICS.items()}
    ds = xr.Dataset(data, coords={"run": runs, "coefficient": list(COEFFICIENT_NAMES)}, attrs={"sample": label})
    ds["stable"] = ("run", np.array([result["stable"][r] for r in runs], dtype=np.int8))
    ds["delta"] = ("coefficient", np.asarray(delta, dtype=float))
    return ds


@dataclass(frozen=True)
class SampleWork:
    """The work unit of one sample: everything it needs as data.

    :func:`run_sample` runs it, in this process or on a worker; :meth:`inputs` keys its cache entry.

    Parameters
    ----------
    label : str
        Sample name.
    delta : tuple of float
        Normalised perturbation.
    vessel : Vessel
        The nominal vessel with its hydrodynamic data (the sample perturbs its coefficients).
    controllers : tuple of (str, ControllerData or MpcDesign)
        Run label and controller matrices (or MPC design), in run order; the same for every sample.
    settings : RobustnessSettings
        Sea, box size and loop, shared by the samples.
    """

    label: str
    delta: tuple[float, ...]
    vessel: Vessel
    controllers: tuple[tuple[str, UnitController], ...]
    settings: RobustnessSettings

    def inputs(self) -> dict:
        """Everything that determines the sample's result (the cache key's inputs)."""
        return unit_inputs("robustness-sample", self.vessel, self.controllers, self.settings, delta=list(self.delta))


def run_sample(work: SampleWork) -> tuple[xr.Dataset, float]:
    """Worker side of a sample: evaluate it from the data of the work unit.

    Parameters
    ----------
    work : SampleWork
        The sample and its data.

    Returns
    -------
    (xarray.Dataset, float)
        :func:`sample_dataset` of the sample and the compute time [s].
    """
    delta = np.asarray(work.delta)
    return timed(lambda: sample_dataset(work.label, delta, evaluate_sample(delta, built_controllers(work.controllers),
                                                                           work.settings, work.vessel)))


def monte_carlo(controllers: Mapping[str, ControllerSource], settings: RobustnessSettings, n_samples: int = 50,
                seed: int = 0, extra_points: dict[str, Sequence[float]] | None = None, n_jobs: int = 2, *,
                scheduler: str | None = None, cache_dir: str | Path | None = None,
                vessel: Vessel | None = None) -> xr.Dataset:
    """Monte Carlo over the coefficient box, plus named extra points.

    Parameters
    ----------
    controllers : mapping
        Run label → controller (or its file, read in this process).
    settings : RobustnessSettings
        Shared settings.
    n_samples : int
        Number of uniform random samples of the box.
    seed : int
        Seed of the samples.
    extra_points : dict, optional
        Name → δ (e.g. ``{"mu_worst_case": δ}``), run after the samples.
    n_jobs : int
        Local worker processes (1: in this process).
    scheduler : str, optional
        Address of a Dask scheduler to run the samples on.
    cache_dir : path-like, optional
        Folder of the per-sample cache entries; None: nothing is stored.
    vessel : Vessel, optional
        The vessel's data; default: loaded from ``settings.vessel``.

    Returns
    -------
    xarray.Dataset
        Over (``sample``, ``run``): ``stable``, ``rms_heave``, ``rms_pitch``, ``msi_bow`` and the reductions
        ``heave_reduction``, ``pitch_reduction``, ``msi_reduction`` [%] vs the same vessel uncontrolled;
        ``delta(sample, coefficient)``.

    Raises
    ------
    IncompleteRunError
        If some samples failed (after every other sample has finished).
    """
    vessel = vessel or load_vessel(settings.vessel)
    nominal = design_coefficients(vessel, settings.scenario)
    box = parameter_box(nominal, settings.uncertainty)
    points = {f"mc{i:03d}": d for i, d in enumerate(box.sample(n_samples, seed))}
    for name, d in (extra_points or {}).items():
        points[name] = np.asarray(d, dtype=float)
    data = controller_data({k: as_controller(c) for k, c in controllers.items()})
    works = [SampleWork(label, tuple(float(x) for x in d), vessel, data, settings) for label, d in points.items()]
    done = _cached_samples(works, cache_dir)
    todo = [w for w in works if w.label not in done]
    by_label = {w.label: w for w in todo}

    def store(label: str, outcome: tuple[xr.Dataset, float]) -> None:
        sample, seconds = outcome
        if cache_dir is not None:
            Entry.of(label, by_label[label].inputs(), cache_dir).write(sample, seconds)
        done[label] = sample

    units = [WorkUnit(w.label, run_sample, w) for w in todo]
    failures = run_units(units, store, n_jobs=n_jobs, scheduler=scheduler, total=len(works), unit_name="sample")
    if failures:
        raise IncompleteRunError(failures, total=len(works), unit="sample")
    attrs = {"sample_seed": seed, "n_samples": n_samples, "vessel_sha256": digest(vessel),
             "options_json": json.dumps(options_of(settings), sort_keys=True)}
    return _pack([done[w.label] for w in works], ["none", *controllers], settings, attrs)


@dataclass(frozen=True)
class WorstCase:
    """The μ-analysis worst case of the μ controller on the box boundary.

    Parameters
    ----------
    delta : ndarray, shape (8,)
        Relative coefficient perturbation, ``max |δ_i| = 1``.
    mu_lower : float
        Robust-stability μ lower bound it certifies.
    omega : float
        Frequency of that bound [rad/s].
    """

    delta: np.ndarray
    mu_lower: float
    omega: float


def robustness_study(vessel: Vessel, point: DesignPoint, settings: RobustnessSettings, design_cache: str | Path,
                     n_samples: int, seed: int, *, n_jobs: int = 2, scheduler: str | None = None,
                     cache_dir: str | Path | None = None) -> tuple[xr.Dataset, WorstCase]:
    """The robustness study: the design point's controllers over the box, its nominal and μ worst case.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    point : DesignPoint
        Design point of the controllers (and the box size).
    settings : RobustnessSettings
        Sea, record and plant of every sample.
    design_cache : path-like
        Design cache (:func:`ridecontrol.study.controllers.cached_controllers`).
    n_samples, seed : int
        How many uniform samples of the box, drawn with which seed.
    n_jobs, scheduler, cache_dir
        Where the samples run and are kept, as for :func:`monte_carlo`.

    Returns
    -------
    xarray.Dataset
        :func:`monte_carlo`'s samples plus the points ``nominal`` (δ = 0) and ``mu_worst``.
    WorstCase
        The μ worst case run as ``mu_worst``.
    """
    files = cached_controllers(vessel, point, ("mu", "pd", "pd-rms", "mpc"), design_cache)
    worst = WorstCase(*worst_case_delta(vessel, point, files["mu"]))
    logger.info("μ-analysis worst case: robust-stability μ lower bound %.3f at %.3f rad/s; δ on the box boundary = "
                "[%s]", worst.mu_lower, worst.omega, ", ".join(f"{d:+.2f}" for d in worst.delta))
    mc = monte_carlo({k: files[k] for k in STUDY_RUNS}, settings, n_samples=n_samples, seed=seed,
                     extra_points={"nominal": [0.0] * N_DELTA, "mu_worst": worst.delta}, n_jobs=n_jobs,
                     scheduler=scheduler, cache_dir=cache_dir, vessel=vessel)
    return mc, worst


def _cached_samples(works: Sequence[SampleWork], cache_dir: str | Path | None) -> dict[str, xr.Dataset]:
    """Samples with a valid cache entry (logging why a present entry is not used); none without a cache folder."""
    if cache_dir is None:
        return {}
    prepare_folder(cache_dir, field="outdir")
    return find_entries([Entry.of(work.label, work.inputs(), cache_dir) for work in works], "sample")


def _pack(samples: Sequence[xr.Dataset], runs: list[str], settings: RobustnessSettings, attrs: dict) -> xr.Dataset:
    """Stack the samples' datasets (fresh or from the cache: the values, not their storage types, are used)."""
    labels = [str(s.attrs["sample"]) for s in samples]
    data = {m: np.array([s[m].sel(run=runs).values for s in samples], dtype=float) for m in METRICS}
    stable = np.array([s["stable"].sel(run=runs).values for s in samples], dtype=bool)
    deltas = np.array([s["delta"].values for s in samples], dtype=float)
    ds = xr.Dataset(coords={"sample": labels, "run": runs, "coefficient": list(COEFFICIENT_NAMES)})
    for m, units in METRICS.items():
        ds[m] = (("sample", "run"), data[m], {"units": units})
    ds["stable"] = (("sample", "run"), stable, {"long_name": "closed loop stable (linear: eigenvalues; MPC: finite record)"})
    for _, metric, name in REDUCTIONS:
        ref = data[metric][:, :1]
        ds[name] = (("sample", "run"), np.vectorize(reduction)(data[metric], ref),
                    {"units": "%", "long_name": f"reduction of {metric} vs the same vessel uncontrolled"})
    ds["delta"] = (("sample", "coefficient"), deltas, {"long_name": "normalised perturbation, |δ| ≤ 1 in the box"})
    sc = settings.scenario
    ds.attrs = {"uncertainty": settings.uncertainty, "plant": settings.plant, "hs": sc.sea_state.hs, "tp": sc.sea_state.tp,
                "speed": sc.speed, "duration": sc.duration, "seed": sc.seed, "allocator": settings.allocator.label,
                "dt": sc.dt, "start_time": settings.start_time, "vessel": str(settings.vessel),
                "result_format": RESULT_FORMAT_VERSION, **attrs}
    return ds


def spread_statistics(values: np.ndarray) -> tuple[float, float, float, float, float]:
    """Min, 5th percentile, median, 95th percentile and max of the finite values (all NaN if none is finite).

    Parameters
    ----------
    values : ndarray
        Reductions over the samples [%]; NaN where the closed loop was unstable.

    Returns
    -------
    tuple of float
        ``(min, p5, median, p95, max)``; NaN each when no sample is stable, so that a controller
        unstable everywhere still gets its row.
    """
    v = values[np.isfinite(values)]
    if not v.size:
        return (float("nan"),) * 5
    return (float(v.min()), float(np.percentile(v, 5)), float(np.median(v)), float(np.percentile(v, 95)),
            float(v.max()))


def spread_rows(mc: xr.Dataset, nominal: xr.Dataset | None = None) -> tuple[list[str], list[list]]:
    """Spread of each reduction over the Monte Carlo samples, per controller.

    Parameters
    ----------
    mc : xarray.Dataset
        From :func:`monte_carlo`.
    nominal : xarray.Dataset, optional
        Nominal summary over ``run`` to show the nominal reduction beside.

    Returns
    -------
    headers, rows
        Rows: controller × reduction with the count of stable samples, nominal, min, 5 %, median, 95 %, max,
        worst/nominal and the named extra points; a controller stable in no sample shows ``0/N`` stable and
        NaN statistics.
    """
    samples = [s for s in mc["sample"].values if str(s).startswith("mc")]
    # The nominal point, if run, is the "nominal %" column; the other named points get their own.
    extras = [s for s in mc["sample"].values if not str(s).startswith("mc") and s != "nominal"]
    headers = ["controller", "reduction", "stable", "nominal %", "min %", "p5 %", "median %", "p95 %", "max %",
               "min / nominal"] + [f"{e} %" for e in extras]
    rows = []
    for run in [str(r) for r in mc["run"].values if r != "none"]:
        n_stable = int(mc["stable"].sel(run=run, sample=samples).sum())
        for name, base, metric in REDUCTIONS:
            stats = spread_statistics(mc[metric].sel(run=run, sample=samples).values)
            nom = float("nan")
            if nominal is not None:
                nom = reduction(float(nominal[base].sel(run=run)), float(nominal[base].sel(run="none")))
            rows.append([run, name, f"{n_stable}/{len(samples)}", nom, *stats, stats[0] / nom if nom else float("nan")]
                        + [float(mc[metric].sel(run=run, sample=e)) for e in extras])
    return headers, rows
