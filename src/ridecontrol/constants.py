"""Physical constants and unit conversions used throughout ridecontrol.

All quantities inside the package are SI; angles are radians unless a name ends
in ``_deg``.
"""

from __future__ import annotations

__all__ = ["GRAVITY", "KNOT", "PAPER_MODEL_SCALE", "RHO_SEAWATER", "knots_to_ms", "ms_to_knots"]

GRAVITY: float = 9.81
"""Acceleration due to gravity [m/s^2]."""

RHO_SEAWATER: float = 1025.0
"""Density of sea water [kg/m^3]."""

KNOT: float = 1852.0 / 3600.0
"""One knot in m/s."""

PAPER_MODEL_SCALE: float = 22.0
"""Model scale of the paper's towing-tank model (T-foil span 4.690 m vs 213 mm)."""


def knots_to_ms(speed_kn: float) -> float:
    """Convert a speed in knots to m/s.

    Parameters
    ----------
    speed_kn : float
        Speed [kn].

    Returns
    -------
    float
        Speed [m/s].
    """
    return float(speed_kn) * KNOT


def ms_to_knots(speed_ms: float) -> float:
    """Convert a speed in m/s to knots.

    Parameters
    ----------
    speed_ms : float
        Speed [m/s].

    Returns
    -------
    float
        Speed [kn].
    """
    return float(speed_ms) / KNOT
