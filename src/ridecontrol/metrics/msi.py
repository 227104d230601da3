"""Motion sickness incidence (SPEC §8).

O'Hanlon & McCauley (1974) as given by Lloyd (1989), *Seakeeping: ship
behaviour in rough weather*, for a two-hour exposure:

    MSI = 100 · Φ((log10(ā/g) − μ_MSI) / 0.4),   μ_MSI = −0.819 + 2.32 (log10 ω_e)²

with ā the mean absolute vertical acceleration [m/s²] and ω_e the encounter
(circular) frequency of the acceleration [rad/s].
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import GRAVITY
from .motions import mean_circular_frequency

__all__ = ["msi_from_mean_acceleration", "msi_from_record"]


def msi_from_mean_acceleration(mean_abs_acceleration: float, omega_e: float, g: float = GRAVITY) -> float:
    """MSI [%] from the mean absolute vertical acceleration and its frequency.

    Parameters
    ----------
    mean_abs_acceleration : float
        ā = mean |a| [m/s²].
    omega_e : float
        Characteristic encounter frequency of the acceleration [rad/s].
    g : float
        Gravity [m/s²].

    Returns
    -------
    float
        Percentage of people who vomit within two hours.
    """
    if mean_abs_acceleration <= 0.0 or omega_e <= 0.0:
        return 0.0
    mu = -0.819 + 2.32 * math.log10(omega_e) ** 2
    z = (math.log10(mean_abs_acceleration / g) - mu) / 0.4
    return 100.0 * 0.5 * math.erfc(-z / math.sqrt(2.0))


def msi_from_record(vertical_acceleration: np.ndarray, dt: float, g: float = GRAVITY) -> float:
    """MSI [%] of a vertical-acceleration record.

    ā is the record's mean absolute value and ω_e its mean circular frequency
    √(m2/m0).

    Parameters
    ----------
    vertical_acceleration : ndarray
        Vertical acceleration at the point of interest [m/s²].
    dt : float
        Sampling interval [s].
    g : float
        Gravity [m/s²].

    Returns
    -------
    float
        MSI [%].
    """
    a = np.asarray(vertical_acceleration, dtype=float)
    a = a - a.mean()
    return msi_from_mean_acceleration(float(np.mean(np.abs(a))), mean_circular_frequency(a, dt), g)
