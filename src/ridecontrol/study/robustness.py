"""Robustness Monte Carlo over the coefficient box (issue 5 item 4).

Each sample is a vessel whose eight coefficients A33…B55 are perturbed inside
the ±p box (paper §4); the controllers, designed on the nominal model, fly it
in the same seeded sea. Reductions are taken against the *same perturbed*
vessel uncontrolled. Extra named points (e.g. the worst case found by μ
analysis) are run the same way.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..optimal.mpc_file import load_any_controller
from ..errors import UnstableSystemError
from ..simulation.closedloop import LoopSettings
from ..simulation.scenario import Scenario, design_coefficients
from ..uncertainty.lft import COEFFICIENT_NAMES, parameter_box
from ..vessel.vessel import load_vessel
from .evaluation import AllocatorChoice, reduction, run_controller, summarise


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
    """

    vessel: str
    scenario: Scenario
    uncertainty: float
    allocator: AllocatorChoice
    loop: LoopSettings = LoopSettings()
    start_time: float = 30.0


def evaluate_sample(delta: np.ndarray, controller_files: dict[str, str], settings: RobustnessSettings) -> dict:
    """Run one perturbed vessel uncontrolled and with each controller.

    Parameters
    ----------
    delta : ndarray, shape (8,)
        Normalised perturbation (|δ_i| ≤ 1 inside the box).
    controller_files : dict
        Run label → controller file.
    settings : RobustnessSettings
        Shared settings.

    Returns
    -------
    dict
        ``{"stable": {label: bool}, "summary": {label: metrics or None}}``.
    """
    vessel = load_vessel(settings.vessel)
    nominal = design_coefficients(vessel, settings.scenario)
    true = parameter_box(nominal, settings.uncertainty).coefficients(delta)
    out = {"stable": {"none": True}, "summary": {}}
    ds = run_controller(vessel, settings.scenario, None, settings.allocator, settings.loop, true, nominal).dataset
    out["summary"]["none"] = summarise(ds, settings.start_time)
    for label, path in controller_files.items():
        try:
            run = run_controller(vessel, settings.scenario, load_any_controller(path), settings.allocator, settings.loop,
                                 true, nominal)
        except UnstableSystemError:
            out["stable"][label], out["summary"][label] = False, None
            continue
        out["stable"][label] = True
        out["summary"][label] = summarise(run.dataset, settings.start_time)
    return out


def monte_carlo(controller_files: dict[str, str], settings: RobustnessSettings, n_samples: int = 50,
                seed: int = 0, extra_points: dict[str, Sequence[float]] | None = None, n_jobs: int = 2,
                show_progress: bool = True) -> xr.Dataset:
    """Monte Carlo over the coefficient box, plus named extra points.

    Parameters
    ----------
    controller_files : dict
        Run label → controller file.
    settings : RobustnessSettings
        Shared settings.
    n_samples : int
        Number of uniform random samples of the box.
    seed : int
        Seed of the samples.
    extra_points : dict, optional
        Name → δ (e.g. ``{"mu_worst_case": δ}``), run after the samples.
    n_jobs : int
        Worker processes.
    show_progress : bool
        Progress bar.

    Returns
    -------
    xarray.Dataset
        Over (``sample``, ``run``): ``stable``, ``rms_heave``, ``rms_pitch``, ``msi_bow`` and the reductions
        ``heave_reduction``, ``pitch_reduction``, ``msi_reduction`` [%] vs the same vessel uncontrolled;
        ``delta(sample, coefficient)``.
    """
    import joblib

    nominal = design_coefficients(load_vessel(settings.vessel), settings.scenario)
    box_samples = parameter_box(nominal, settings.uncertainty).sample(n_samples, seed)
    labels = [f"mc{i:03d}" for i in range(n_samples)]
    deltas = list(box_samples)
    for name, d in (extra_points or {}).items():
        labels.append(name)
        deltas.append(np.asarray(d, dtype=float))
    jobs = [joblib.delayed(evaluate_sample)(d, controller_files, settings) for d in deltas]
    results = joblib.Parallel(n_jobs=n_jobs, return_as="generator")(jobs)
    if show_progress:
        from tqdm import tqdm

        results = tqdm(results, total=len(jobs), desc="samples", unit="sample")
    results = list(results)
    return _pack(labels, np.array(deltas), results, ["none", *controller_files], settings)


def _pack(labels, deltas, results, runs, settings: RobustnessSettings) -> xr.Dataset:
    metrics = ("rms_heave", "rms_pitch", "msi_bow", "driving_energy")
    shape = (len(labels), len(runs))
    data = {m: np.full(shape, np.nan) for m in metrics}
    stable = np.zeros(shape, dtype=bool)
    for i, res in enumerate(results):
        for j, run in enumerate(runs):
            stable[i, j] = res["stable"][run]
            if res["summary"][run] is not None:
                for m in metrics:
                    data[m][i, j] = res["summary"][run][m]
    ds = xr.Dataset(coords={"sample": labels, "run": runs, "coefficient": list(COEFFICIENT_NAMES)})
    units = {"rms_heave": "m", "rms_pitch": "rad", "msi_bow": "%", "driving_energy": "J"}
    for m in metrics:
        ds[m] = (("sample", "run"), data[m], {"units": units[m]})
    ds["stable"] = (("sample", "run"), stable, {"long_name": "linear closed loop stable"})
    for metric, name in (("rms_heave", "heave_reduction"), ("rms_pitch", "pitch_reduction"),
                         ("msi_bow", "msi_reduction")):
        ref = data[metric][:, :1]
        ds[name] = (("sample", "run"), np.vectorize(reduction)(data[metric], ref),
                    {"units": "%", "long_name": f"reduction of {metric} vs the same vessel uncontrolled"})
    ds["delta"] = (("sample", "coefficient"), deltas, {"long_name": "normalised perturbation, |δ| ≤ 1 in the box"})
    sc = settings.scenario
    ds.attrs = {"uncertainty": settings.uncertainty, "hs": sc.sea_state.hs, "tp": sc.sea_state.tp,
                "speed": sc.speed, "duration": sc.duration, "seed": sc.seed, "allocator": settings.allocator.label}
    return ds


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
        Rows: controller × reduction with nominal, min, 5 %, median, 95 %, max, worst/nominal and the
        named extra points.
    """
    samples = [s for s in mc["sample"].values if str(s).startswith("mc")]
    # The nominal point, if run, is the "nominal %" column; the other named points get their own.
    extras = [s for s in mc["sample"].values if not str(s).startswith("mc") and s != "nominal"]
    headers = ["controller", "reduction", "stable", "nominal %", "min %", "p5 %", "median %", "p95 %", "max %",
               "min / nominal"] + [f"{e} %" for e in extras]
    rows = []
    for run in [str(r) for r in mc["run"].values if r != "none"]:
        n_stable = int(mc["stable"].sel(run=run, sample=samples).sum())
        for name, metric in (("heave", "heave_reduction"), ("pitch", "pitch_reduction"), ("bow MSI", "msi_reduction")):
            v = mc[metric].sel(run=run, sample=samples).values
            v = v[np.isfinite(v)]
            nom = float("nan")
            if nominal is not None:
                base = {"heave": "rms_heave", "pitch": "rms_pitch", "bow MSI": "msi_bow"}[name]
                nom = reduction(float(nominal[base].sel(run=run)), float(nominal[base].sel(run="none")))
            lo = float(v.min()) if v.size else float("nan")
            rows.append([run, name, f"{n_stable}/{len(samples)}", nom, lo, float(np.percentile(v, 5)),
                         float(np.median(v)), float(np.percentile(v, 95)), float(v.max()),
                         lo / nom if nom else float("nan")]
                        + [float(mc[metric].sel(run=run, sample=e)) for e in extras])
    return headers, rows
