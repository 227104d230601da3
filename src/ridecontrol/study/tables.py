"""Comparison tables of study results (values and % reductions vs uncontrolled and vs PD) and the metrics table
of one run."""

from __future__ import annotations

import xarray as xr

from ..metrics.tables import DISPLAY_FACTORS, column, display_unit
from ..scaling import FroudeScale
from ..simulation.results import froude_factor
from .evaluation import attainable_share, reduction

__all__ = ["SHARE_RUNS", "TABLE_FIGURES", "TABLE_METRICS", "comparison_rows", "grid_rows", "metrics_rows",
           "share_runs"]

SHARE_RUNS: tuple[tuple[str, str], ...] = (("pd-rms", "PD-rms"), ("mu", "μ"), ("mpc", "MPC"))
"""(run label, column title) of the controllers whose shares of the attainable reduction the grid table shows."""

TABLE_FIGURES: tuple[tuple[str, str], ...] = (("rms_heave", "heave"), ("rms_pitch", "pitch"), ("msi_bow", "bow-acc"))
"""(metric, limit objective that bounds it) of the heave/pitch/MSI columns of the grid table."""

TABLE_METRICS: tuple[tuple[str, str, float], ...] = (
    column("rms_heave", "RMS heave", "m"), column("rms_pitch", "RMS pitch", "deg"),
    column("rms_heave_acceleration", "RMS heave acc.", "m/s²"),
    column("rms_pitch_acceleration", "RMS pitch acc.", "deg/s²"),
    column("rms_bow_acceleration", "RMS bow acc.", "m/s²"), column("msi_bow", "bow MSI", "%"))
"""(metric, column title, display factor) shown in comparison tables."""


def comparison_rows(summary: xr.Dataset, runs: tuple[str, ...] | None = None, reference: str = "none",
                    controller: str = "mu", baselines: tuple[str, ...] = ("pd", "pd-rms")
                    ) -> tuple[list[str], list[list]]:
    """One row per metric: the value of each run, each run's reduction, and the controller's lead over baselines.

    Parameters
    ----------
    summary : xarray.Dataset
        Summary over ``run`` (from :func:`ridecontrol.study.evaluation.summary_dataset`).
    runs : tuple of str, optional
        Runs to show, in order (default: all).
    reference : str
        Uncontrolled run label.
    controller : str
        Run under test.
    baselines : tuple of str
        Runs the controller is compared with (those present are shown), in
        percentage points of reduction vs the uncontrolled vessel.

    Returns
    -------
    headers, rows
        The table.
    """
    labels = list(runs) if runs is not None else [str(r) for r in summary["run"].values]
    controlled = [r for r in labels if r != reference]
    leads = [b for b in baselines if b in labels and controller in labels]
    headers = ["metric"] + labels + [f"{r} vs {reference} %" for r in controlled] + \
              [f"{controller} lead over {b} [pts]" for b in leads]
    rows = []
    for metric, title, factor in TABLE_METRICS:
        v = {r: float(summary[metric].sel(run=r)) for r in labels}
        red = {r: reduction(v[r], v[reference]) for r in controlled}
        row = [title] + [v[r] * factor for r in labels] + [red[r] for r in controlled]
        row += [red[controller] - red[b] for b in leads]
        rows.append(row)
    rows.append(["driving energy [kJ]"] + [float(summary["driving_energy"].sel(run=r)) / 1e3 for r in labels]
                + [""] * (len(controlled) + len(leads)))
    return headers, rows


def grid_rows(grid: xr.Dataset, controller: str = "mu", baseline: str = "pd") -> tuple[list[str], list[list]]:
    """Table-4 analogue: per case, RMS values, reductions vs uncontrolled and vs PD, bow MSI and energy.

    Parameters
    ----------
    grid : xarray.Dataset
        From :func:`ridecontrol.study.grid.run_grid`.
    controller, baseline : str
        Run labels of the controller under test and the baseline.

    Returns
    -------
    headers, rows
        The table.
    """
    fair = "pd-rms" in [str(r) for r in grid["run"].values]
    headers = ["SSN", "Hs [m]", "speed [kn]", "RMS heave none/PD/μ [m]", "RMS pitch none/PD/μ [deg]",
               "heave red. μ/PD vs none %", "pitch red. μ/PD vs none %", "bow MSI none/PD/μ [%]",
               "μ vs PD heave/pitch/MSI [pts]", "energy PD/μ [kJ]"]
    if fair:
        headers += ["μ vs PD-rms heave/pitch/MSI [pts]"]
    runs = [str(r) for r in grid["run"].values]
    mpc = "mpc" in runs
    if mpc:
        headers += ["MPC heave/pitch/MSI red. vs none %"] + (["MPC vs PD-rms heave/pitch/MSI [pts]"] if fair else [])
    shared = share_runs(runs)
    if shared:
        headers += ["limit heave/pitch/MSI red. vs none %"] + [f"share {dict(SHARE_RUNS)[r]} heave/pitch/MSI %"
                                                              for r in shared]
    rows = []
    deg = DISPLAY_FACTORS["deg"]
    for case in grid["case"].values:
        g = grid.sel(case=case)

        def val(metric: str, run: str) -> float:
            return float(g[metric].sel(run=run))

        red = {(m, r): reduction(val(m, r), val(m, "none")) for m in ("rms_heave", "rms_pitch", "msi_bow")
               for r in (baseline, controller)}
        rows.append([
            int(g["sea_state"]), float(g["hs"]), float(g["speed_kn"]),
            "/".join(f"{val('rms_heave', r):.3f}" for r in ("none", baseline, controller)),
            "/".join(f"{val('rms_pitch', r) * deg:.3f}" for r in ("none", baseline, controller)),
            f"{red['rms_heave', controller]:.1f}/{red['rms_heave', baseline]:.1f}",
            f"{red['rms_pitch', controller]:.1f}/{red['rms_pitch', baseline]:.1f}",
            "/".join(f"{val('msi_bow', r):.1f}" for r in ("none", baseline, controller)),
            "/".join(f"{red[m, controller] - red[m, baseline]:.1f}" for m in ("rms_heave", "rms_pitch", "msi_bow")),
            f"{val('driving_energy', baseline) / 1e3:.0f}/{val('driving_energy', controller) / 1e3:.0f}",
        ] + ([_lead(val, controller, "pd-rms")] if fair else [])
          + (["/".join(f"{reduction(val(m, 'mpc'), val(m, 'none')):.1f}" for m in ("rms_heave", "rms_pitch", "msi_bow"))]
             if mpc else [])
          + ([_lead(val, "mpc", "pd-rms")] if mpc and fair else [])
          + (_share_cells(val, shared) if shared else []))
    return headers, rows


def share_runs(runs: list[str]) -> list[str]:
    """The controllers whose shares of the attainable reduction the grid table shows (empty without limits).

    Parameters
    ----------
    runs : list of str
        The grid's run labels.

    Returns
    -------
    list of str
        Those of :data:`SHARE_RUNS` present, if every limit of :data:`TABLE_FIGURES` was solved.
    """
    if not all(f"limit-{objective}" in runs for _, objective in TABLE_FIGURES):
        return []
    return [r for r, _ in SHARE_RUNS if r in runs]


def _share_cells(val, runs: list[str]) -> list[str]:
    """The limit's reductions, then each run's ``heave/pitch/MSI`` shares of the attainable reduction [%]."""
    def limit(metric: str, objective: str) -> float:
        return val(metric, f"limit-{objective}")

    cells = ["/".join(f"{reduction(limit(m, o), val(m, 'none')):.1f}" for m, o in TABLE_FIGURES)]
    for run in runs:
        cells.append("/".join(f"{100 * attainable_share(val(m, run), val(m, 'none'), limit(m, o)):.1f}"
                              for m, o in TABLE_FIGURES))
    return cells


def _lead(val, controller: str, baseline: str) -> str:
    """``heave/pitch/MSI`` lead of the controller over a baseline in points of reduction."""
    leads = []
    for m in ("rms_heave", "rms_pitch", "msi_bow"):
        ref = val(m, "none")
        leads.append(reduction(val(m, controller), ref) - reduction(val(m, baseline), ref))
    return "/".join(f"{x:.1f}" for x in leads)


def metrics_rows(stats: xr.Dataset, predicted: dict[str, float] | None,
                 scale: FroudeScale) -> tuple[list[str], list[list]]:
    """Table of RMS (simulated and frequency-domain), significant and peak values, then MSI.

    Parameters
    ----------
    stats : xarray.Dataset
        From :func:`ridecontrol.metrics.summary.motion_statistics` (full scale).
    predicted : dict or None
        Frequency-domain RMS by quantity (full scale); None (closed loop) leaves its columns out.
    scale : FroudeScale
        Scale at which values are shown (MSI is always full scale).

    Returns
    -------
    headers, rows
        The table.
    """
    with_prediction = predicted is not None
    headers = ["quantity", "unit", "RMS sim"] + (["RMS freq-domain", "diff %"] if with_prediction else []) + \
        ["significant (4σ)", "peak"]
    rows: list[list] = []
    for q in stats["quantity"].values:
        units = str(stats["units"].sel(quantity=q).values)
        unit, factor = display_unit(units)
        factor *= froude_factor(units, scale.ratio)
        sim = stats["value"].sel(quantity=q)
        rms_sim = float(sim.sel(statistic="rms")) * factor
        row = [str(q), unit, rms_sim]
        if with_prediction:
            rms_fd = predicted[q] * factor if q in predicted else float("nan")
            row += [rms_fd, 100.0 * (rms_sim - rms_fd) / rms_fd if rms_fd else float("nan")]
        rows.append(row + [float(sim.sel(statistic="significant")) * factor, float(sim.sel(statistic="peak")) * factor])
    blanks = [""] * (len(headers) - 3)
    for point in stats["point"].values:
        rows.append([f"MSI {point} (full scale, 2 h)", "%", float(stats["msi"].sel(point=point))] + blanks)
    return headers, rows
