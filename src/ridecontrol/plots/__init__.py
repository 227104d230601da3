"""Figures of the studies (μ curves, RAOs, time histories) drawn with matplotlib on its file-only backend.

matplotlib is imported when a figure is drawn, not with the package.

plot_mu (:mod:`.mu`)
    The μ curves of a design (robust stability, nominal and robust performance).
plot_raos (:mod:`.rao`)
    The heave and pitch RAOs of a vessel.
plot_panels (:mod:`.timeseries`)
    Time histories of runs, one panel per quantity.
"""

from __future__ import annotations

from .mu import plot_mu
from .rao import plot_raos
from .timeseries import plot_panels

__all__ = ["plot_mu", "plot_panels", "plot_raos"]
