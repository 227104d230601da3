"""Encounter-frequency mapping for a ship at forward speed in head seas (SPEC §2).

Head seas: waves travel towards −x (Capytaine ``wave_direction = π``) while the
ship moves towards +x, so ω_e = ω + ω²U/g and S_e(ω_e) = S(ω)/(1 + 2ωU/g).
"""

from __future__ import annotations

import numpy as np

from ..constants import GRAVITY

__all__ = ["encounter_frequency", "encounter_jacobian", "encounter_peak_frequency", "encounter_spectrum",
           "wave_frequency"]


def encounter_frequency(omega: np.ndarray | float, speed: float, g: float = GRAVITY) -> np.ndarray:
    """Encounter frequency ω_e = ω + ω²U/g in head seas.

    Parameters
    ----------
    omega : array_like
        Wave frequency [rad/s].
    speed : float
        Forward speed U [m/s], ≥ 0.
    g : float
        Gravity [m/s²].

    Returns
    -------
    ndarray
        Encounter frequency [rad/s].
    """
    w = np.asarray(omega, dtype=float)
    return w + w**2 * speed / g


def wave_frequency(encounter_omega: np.ndarray | float, speed: float, g: float = GRAVITY) -> np.ndarray:
    """Invert the head-sea mapping: the wave frequency met at encounter frequency ω_e.

    Parameters
    ----------
    encounter_omega : array_like
        Encounter frequency [rad/s], ≥ 0.
    speed, g : float
        Forward speed U [m/s], ≥ 0, and gravity [m/s²]; at U = 0 ω equals ω_e.

    Returns
    -------
    ndarray
        Wave frequency ω [rad/s] with ω + ω²U/g = ω_e.
    """
    we = np.asarray(encounter_omega, dtype=float)
    if speed == 0.0:
        return we.copy()
    # Root of (U/g) ω² + ω − ω_e = 0 written to avoid cancellation at small U ω_e.
    return 2.0 * we / (1.0 + np.sqrt(1.0 + 4.0 * speed * we / g))


def encounter_jacobian(omega: np.ndarray | float, speed: float, g: float = GRAVITY) -> np.ndarray:
    """dω_e/dω = 1 + 2ωU/g in head seas.

    Parameters
    ----------
    omega : array_like
        Wave frequency at which the slope is taken [rad/s].
    speed : float
        Forward speed U [m/s]; at U = 0 the slope is 1.
    g : float
        Gravity [m/s²].

    Returns
    -------
    ndarray
        dω_e/dω [-], ≥ 1 for U ≥ 0.
    """
    return 1.0 + 2.0 * np.asarray(omega, dtype=float) * speed / g


def encounter_spectrum(spectrum, encounter_omega: np.ndarray, speed: float, g: float = GRAVITY) -> np.ndarray:
    """Encounter spectrum S_e(ω_e) = S(ω)/(1 + 2ωU/g) in head seas.

    Parameters
    ----------
    spectrum : callable
        Wave spectrum S(ω) [m² s/rad], called at the wave frequencies met.
    encounter_omega : ndarray
        Encounter frequencies at which S_e is wanted [rad/s].
    speed, g : float
        Forward speed U [m/s] and gravity [m/s²], which map each ω_e back to its ω.

    Returns
    -------
    ndarray
        S_e [m² s/rad]; it has the same zeroth moment as S.
    """
    w = wave_frequency(encounter_omega, speed, g)
    return spectrum(w) / encounter_jacobian(w, speed, g)


def encounter_peak_frequency(spectrum, speed: float, peak_omega: float, g: float = GRAVITY) -> float:
    """Encounter frequency at which the head-sea encounter spectrum peaks.

    The Jacobian shifts the peak of S_e slightly below the image of the wave
    spectrum's peak; it is found on a fine grid and refined by a parabola.

    Parameters
    ----------
    spectrum : callable
        Wave spectrum S(ω), as for :func:`encounter_spectrum`.
    speed : float
        Forward speed U [m/s]; the search grid spans 0.3 to 2 times the image of ``peak_omega``.
    peak_omega : float
        Peak frequency of S [rad/s], used to place the search grid.
    g : float
        Gravity [m/s²].

    Returns
    -------
    float
        Peak encounter frequency [rad/s].
    """
    we_peak_guess = float(encounter_frequency(peak_omega, speed, g))
    we = np.linspace(0.3 * we_peak_guess, 2.0 * we_peak_guess, 4001)
    se = encounter_spectrum(spectrum, we, speed, g)
    i = int(np.clip(np.argmax(se), 1, len(we) - 2))
    y0, y1, y2 = se[i - 1], se[i], se[i + 1]
    denom = y0 - 2.0 * y1 + y2
    shift = 0.0 if denom == 0 else 0.5 * (y0 - y2) / denom
    return float(we[i] + shift * (we[1] - we[0]))
