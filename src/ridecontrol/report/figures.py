"""Figures of the report, embedded as data URIs (no file or network access from the page).

Figures drawn here are SVG (sharp on screen and in print, text as paths so no font
is needed); PNG figures a study already wrote are embedded as they are.
"""

from __future__ import annotations

import base64
import io

import numpy as np
import xarray as xr

from ..actuators.actuator_set import ActuatorSet
from ..constants import KNOT
from ..plots.backend import pyplot
from ..plots.rao import plot_raos
from ..study.layout import UNCONTROLLED


def png_data_uri(data: bytes) -> str:
    """``data:`` URI of PNG bytes.

    Parameters
    ----------
    data : bytes
        PNG file content (a figure the study wrote), embedded unchanged.

    Returns
    -------
    str
        ``data:image/png;base64,…``.
    """
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


def svg_data_uri(fig) -> str:
    """``data:`` URI of a matplotlib figure drawn as SVG; the figure is closed.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.

    Returns
    -------
    str
        The URI.
    """
    plt = pyplot()
    buffer = io.BytesIO()
    # A fixed hash salt keeps the SVG (and so the report) identical between runs.
    with plt.rc_context({"svg.hashsalt": "ridecontrol", "svg.fonttype": "path"}):
        fig.savefig(buffer, format="svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    return "data:image/svg+xml;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def layout_sketch(x_transom: float, x_bow: float, draft: float, actuators: ActuatorSet, tfoil_z: float,
                  tab_z: float, title: str = ""):
    """Side elevation of the waterline, the centre of gravity, the T-foils and the trim tabs.

    Parameters
    ----------
    x_transom, x_bow : float
        Ends of the waterline [m] (body axes, origin above the CG).
    draft : float
        Draft [m].
    actuators : ActuatorSet
        Positions and sizes of the T-foils and tabs.
    tfoil_z, tab_z : float
        Depth of the T-foil and the tab [m] (z up, negative below the waterline).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The sketch.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 2.6))
    hull_x = [x_transom, x_transom, x_bow - 0.12 * (x_bow - x_transom), x_bow, x_transom]
    hull_z = [0.0, -draft, -draft, 0.0, 0.0]
    ax.fill(hull_x, hull_z, color="#c9d6e3", edgecolor="#34495e", lw=1.2, label="demihull below the waterline")
    ax.axhline(0.0, color="#2980b9", lw=0.8, ls="--")
    ax.plot([0.0], [0.0], marker="+", ms=12, color="black")
    ax.annotate("CG (x = 0)", (0.0, 0.0), xytext=(0, 8), textcoords="offset points", ha="center", fontsize=8)
    tf, tb = actuators.tfoil, actuators.tab
    ax.plot([tf.x, tf.x], [-draft, tfoil_z], color="#7f8c8d", lw=2)
    ax.plot([tf.x - tf.mean_chord / 2, tf.x + tf.mean_chord / 2], [tfoil_z, tfoil_z], color="#c0392b", lw=4,
            label=f"{tf.count} T-foils, {tf.area:.2f} m² each")
    ax.plot([tb.x, tb.x - tb.chord], [tab_z, tab_z - tb.chord * 0.3], color="#27ae60", lw=4,
            label=f"{tb.count} trim tabs, {tb.span:.2f} m × {tb.chord:.2f} m")
    for x, z, name in ((tf.x, tfoil_z, "T-foil"), (tb.x, tab_z, "trim tab")):
        ax.annotate(f"{name}\nx = {x:+.1f} m, z = {z:+.1f} m", (x, z), xytext=(0, -26), textcoords="offset points",
                    ha="center", fontsize=8)
    ax.set_xlim(x_transom - 8.0, x_bow + 5.0)
    ax.set_ylim(min(tfoil_z, tab_z) - 5.0, 5.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (forward →)")
    ax.set_ylabel("z [m]")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.42), ncol=3, frameon=False)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


SPREAD_METRICS: tuple[tuple[str, str], ...] = (
    ("heave_reduction", "RMS heave reduction [%]"),
    ("pitch_reduction", "RMS pitch reduction [%]"),
    ("msi_reduction", "bow MSI reduction [%]"),
)
"""(variable of the robustness file, axis label) of each Monte Carlo panel."""


def spread_figure(mc: xr.Dataset, title: str = ""):
    """Box plot per controller and metric of the Monte Carlo reductions, nominal and μ worst case marked.

    Parameters
    ----------
    mc : xarray.Dataset
        The robustness file (``sample`` × ``run``); samples named ``mc…`` are the random ones.
    title : str
        Title above the panels; default: the number of random samples.

    Returns
    -------
    matplotlib.figure.Figure
        One box-plot axis per reduction of :data:`SPREAD_METRICS` in the file.
    """
    plt = pyplot()
    samples = [str(s) for s in mc["sample"].values]
    random = [s for s in samples if s.startswith("mc")]
    runs = [str(r) for r in mc["run"].values if str(r) != UNCONTROLLED]
    metrics = [(m, label) for m, label in SPREAD_METRICS if m in mc]
    fig, axes = plt.subplots(1, max(len(metrics), 1), figsize=(3.6 * max(len(metrics), 1), 3.4), squeeze=False)
    for ax, (metric, label) in zip(axes[0], metrics):
        values = [mc[metric].sel(sample=random, run=r).values for r in runs]
        ax.boxplot(values, tick_labels=runs, whis=(0, 100), widths=0.5)
        for marker, sample, colour in (("D", "nominal", "#2980b9"), ("x", "mu_worst", "#c0392b")):
            if sample in samples:
                y = [float(mc[metric].sel(sample=sample, run=r)) for r in runs]
                ax.plot(np.arange(1, len(runs) + 1), y, ls="none", marker=marker, color=colour, label=sample)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    axes[0][0].legend(fontsize=7, loc="best")
    fig.suptitle(title or f"{len(random)} Monte Carlo samples (whiskers: min–max)", fontsize=9)
    fig.tight_layout()
    return fig


def rao_figure(vessel_at_speed, title: str = ""):
    """Heave and pitch RAOs of the vessel at one speed (frequency-dependent coefficients).

    Parameters
    ----------
    vessel_at_speed : ridecontrol.vessel.vessel.VesselAtSpeed
        The vessel at its ship speed.
    title : str
        Passed to :func:`ridecontrol.plots.rao.plot_raos`.

    Returns
    -------
    matplotlib.figure.Figure
        The RAOs over the vessel's frequency range, labelled with the speed in knots.
    """
    vessel = vessel_at_speed.vessel
    grid = np.linspace(*vessel.omega_range, 200)
    return plot_raos({f"{vessel_at_speed.speed / KNOT:.1f} kn": vessel_at_speed.raos(grid)}, lwl=vessel.lwl,
                     title=title)


__all__ = ["SPREAD_METRICS", "layout_sketch", "png_data_uri", "rao_figure", "spread_figure",
           "svg_data_uri"]
