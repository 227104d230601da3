"""μ against frequency: robust stability, nominal and robust performance."""

from __future__ import annotations

import xarray as xr

from .backend import pyplot

__all__ = ["plot_mu"]

_CURVES: tuple[tuple[str, str, str], ...] = (
    ("rs", "robust stability (8 real)", "tab:blue"),
    ("np", "nominal performance", "tab:green"),
    ("rp", "robust performance (8 real + 4×4 complex)", "tab:red"),
)


def plot_mu(mu: xr.Dataset, title: str = "", encounter_peak: float | None = None):
    """Plot μ upper (solid) and lower (dashed) bounds against frequency.

    Parameters
    ----------
    mu : xarray.Dataset
        ``rs_upper, rs_lower, np_upper, np_lower, rp_upper, rp_lower`` over ``omega``
        (:func:`ridecontrol.design.mu_design.mu_analysis`).
    title : str
        Figure title.
    encounter_peak : float, optional
        Peak encounter frequency [rad/s], drawn as a vertical line.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (save it with :func:`ridecontrol.io.save_figure`).
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    w = mu["omega"].values
    for key, label, colour in _CURVES:
        upper, lower = mu[f"{key}_upper"].values, mu[f"{key}_lower"].values
        ax.semilogx(w, upper, color=colour, label=f"{label}: upper {upper.max():.3f}")
        ax.semilogx(w, lower, color=colour, linestyle="--", label=f"lower {lower.max():.3f}")
    ax.axhline(1.0, color="k", linewidth=0.8)
    if encounter_peak is not None:
        ax.axvline(encounter_peak, color="0.5", linestyle=":", label=f"encounter peak {encounter_peak:.2f} rad/s")
    ax.set_xlabel("encounter frequency ω [rad/s]")
    ax.set_ylabel("μ")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig
