"""Motion statistics: RMS, significant and peak values, vertical accelerations.

Significant values are double amplitudes, 4·σ (the same definition as Hs).
"""

from __future__ import annotations

import numpy as np

__all__ = ["mean_circular_frequency", "peak", "rms", "significant_double_amplitude", "vertical_acceleration_at"]


def rms(x: np.ndarray) -> float:
    """Root mean square of a record about zero.

    Parameters
    ----------
    x : ndarray
        Samples of a record (any unit); the mean is not removed.

    Returns
    -------
    float
        √(mean(x²)).
    """
    return float(np.sqrt(np.mean(np.square(x))))


def significant_double_amplitude(x: np.ndarray) -> float:
    """Significant double amplitude 4·σ of a zero-mean record (as Hs for waves).

    Parameters
    ----------
    x : ndarray
        Samples of a zero-mean record (the standard deviation is about the mean).

    Returns
    -------
    float
        4 × standard deviation.
    """
    return float(4.0 * np.std(x))


def peak(x: np.ndarray) -> float:
    """Largest absolute value of a record.

    Parameters
    ----------
    x : ndarray
        Samples of a record; the sign of each is ignored.

    Returns
    -------
    float
        max |x|.
    """
    return float(np.max(np.abs(x)))


def vertical_acceleration_at(heave_acceleration: np.ndarray, pitch_acceleration: np.ndarray,
                             x: float) -> np.ndarray:
    """Vertical acceleration of the point at longitudinal position x: a = ξ3'' − x·ξ5''.

    Parameters
    ----------
    heave_acceleration : ndarray
        ξ3'' [m/s²].
    pitch_acceleration : ndarray
        ξ5'' [rad/s²], positive bow down.
    x : float
        Longitudinal position [m], positive forward.

    Returns
    -------
    ndarray
        Vertical acceleration [m/s²].
    """
    return np.asarray(heave_acceleration) - x * np.asarray(pitch_acceleration)


def mean_circular_frequency(x: np.ndarray, dt: float) -> float:
    """Mean circular frequency √(m2/m0) of a zero-mean record, from the variance of its derivative.

    Parameters
    ----------
    x : ndarray
        Samples.
    dt : float
        Sampling interval [s].

    Returns
    -------
    float
        2π/Tz [rad/s].
    """
    dx = np.gradient(np.asarray(x, dtype=float), dt)
    var = np.var(x)
    return float(np.sqrt(np.var(dx) / var)) if var > 0 else 0.0
