"""Time-history figures of simulation results (the paper's Fig. 10 and Fig. 11 layout)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..metrics.tables import column
from ..model.dofs import MOTIONS
from .backend import finish, pyplot

__all__ = ["ACTUATOR_PANELS", "MOTION_PANELS", "plot_panels"]

_MOTION_UNITS: dict[str, tuple[str, str, str]] = {"heave": ("m", "m/s", "m/s²"), "pitch": ("deg", "deg/s", "deg/s²")}
"""Displayed unit of each motion, its velocity and its acceleration."""

MOTION_PANELS: tuple[tuple[str, str, float], ...] = tuple(
    column(f"{m}{suffix}", f"{m}{suffix.replace('_', ' ')}", _MOTION_UNITS[m][i])
    for i, suffix in enumerate(("", "_velocity", "_acceleration")) for m in MOTIONS)
"""(variable, axis label, display factor) of each motion panel: heave and pitch, their rates, their accelerations."""

ACTUATOR_PANELS: tuple[tuple[str, str, float], ...] = tuple(
    column(f"{name}_angle", f"{title} angle", "deg")
    for name, title in (("fin", "fin"), ("flap", "flap"), ("tab", "trim-tab")))
"""(variable, axis label, display factor) of each actuator panel."""


def plot_panels(runs: dict[str, xr.Dataset], panels, window: tuple[float, float] | None = None,
                title: str = ""):
    """One subplot per variable, one line per run.

    Parameters
    ----------
    runs : dict
        Label → simulation Dataset.
    panels : sequence of (variable, label, factor)
        What to draw; variables missing from a run are skipped for that run.
    window : (float, float), optional
        Time window [s] to show; default the whole record.
    title : str
        Title above the panels (none if empty).

    Returns
    -------
    matplotlib.figure.Figure
        One axis per panel on a shared time axis, one line per run.
    """
    plt = pyplot()
    ncols = 2 if len(panels) > 3 else 1
    nrows = int(np.ceil(len(panels) / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(6.5 * ncols, 2.2 * nrows), sharex=True, squeeze=False)
    for ax, (name, label, factor) in zip(axes.flat, panels):
        for run_label, ds in runs.items():
            if name not in ds:
                continue
            part = ds if window is None else ds.sel(time=slice(*window))
            ax.plot(part["time"].values, part[name].values * factor, lw=0.8, label=run_label)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes.flat[0].legend(loc="upper right", fontsize=8)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    return finish(fig, title)
