"""RAO figures."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .backend import finish, pyplot

__all__ = ["plot_raos"]


def plot_raos(raos: dict[str, xr.Dataset], lwl: float | None = None, title: str = ""):
    """Heave RAO |ξ3/a| and non-dimensional pitch RAO |ξ5/(k a)| against wave frequency.

    Parameters
    ----------
    raos : dict
        Label → Dataset from :meth:`ridecontrol.vessel.vessel.VesselAtSpeed.raos`.
    lwl : float, optional
        Waterline length [m]; if given a top axis shows λ/L.
    title : str
        Title above both panels (none if empty).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, heave left and pitch right, one line per label.
    """
    plt = pyplot()
    fig, (ax_h, ax_p) = plt.subplots(1, 2, figsize=(11, 3.8))
    for label, ds in raos.items():
        w = ds["omega"].values
        k = w**2 / 9.81
        ax_h.plot(w, np.abs(ds["heave_rao"].values), label=label)
        ax_p.plot(w, np.abs(ds["pitch_rao"].values) / k, label=label)
    ax_h.set_ylabel("|heave| / a  [-]")
    ax_p.set_ylabel("|pitch| / (k a)  [-]")
    for ax in (ax_h, ax_p):
        ax.set_xlabel("wave frequency ω [rad/s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        if lwl is not None:
            secondary = ax.secondary_xaxis(
                "top", functions=(lambda x: 2 * np.pi * 9.81 / np.maximum(x, 1e-3) ** 2 / lwl,
                                  lambda r: np.sqrt(2 * np.pi * 9.81 / np.maximum(r, 1e-3) / lwl)))
            secondary.set_xticks([0.25, 0.5, 1.0, 2.0, 4.0])
            secondary.set_xlabel("λ / L")
    return finish(fig, title)
