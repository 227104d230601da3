"""The one way the plotting code reaches matplotlib: pyplot on the file-only Agg backend."""

from __future__ import annotations


def pyplot():
    """``matplotlib.pyplot`` with the non-interactive Agg backend selected (figures are only saved to files).

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    # matplotlib is an optional heavy dependency: loaded only when a figure is drawn, not on import of ridecontrol.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # pyplot only after the non-interactive backend is chosen

    return plt


def finish(fig, title: str = ""):
    """Give a figure its title (if any) and lay it out tightly.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, all axes drawn.
    title : str
        Figure title (none if empty).

    Returns
    -------
    matplotlib.figure.Figure
        The same figure.
    """
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


__all__ = ["finish", "pyplot"]
