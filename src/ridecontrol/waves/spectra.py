"""Wave spectra and sea-state presets (SPEC §4).

All spectra are one-sided, in terms of the absolute (wave) circular frequency ω
[rad/s], in m²·s/rad, so that the zeroth moment is m0 = Hs²/16.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, require_range

__all__ = ["NATO_SEA_STATES", "SPECTRA", "ITTCSpectrum", "JONSWAPSpectrum", "SeaState", "make_spectrum",
           "modal_period_from_mean_period", "modal_period_from_zero_crossing_period", "nato_sea_state",
           "spectral_moment"]

# Moment ratios of the two-parameter spectrum S = A ω⁻⁵ exp(−B ω⁻⁴): with
# B = 1949/T0⁴, T1 = 2π B^{-1/4}/Γ(3/4) and Tz = 2π B^{-1/4}/√Γ(1/2).
_B_COEFF = 1949.0
_A_COEFF = 487.0
_T1_OVER_T0 = 2.0 * math.pi / (_B_COEFF**0.25 * math.gamma(0.75))
_TZ_OVER_T0 = 2.0 * math.pi / (_B_COEFF**0.25 * math.sqrt(math.gamma(0.5)))


@dataclass(frozen=True)
class SeaState:
    """A sea state given by significant wave height and modal (peak) period.

    Parameters
    ----------
    hs : float
        Significant wave height [m], > 0.
    tp : float
        Modal (peak) period T0 [s], > 0.
    number : int or None
        NATO sea-state number if it is a preset.
    """

    hs: float
    tp: float
    number: int | None = None

    def __post_init__(self) -> None:
        require_range("hs", self.hs, 0.0, 30.0, low_inclusive=False, unit="m")
        require_range("tp", self.tp, 1.0, 30.0, unit="s")

    @property
    def peak_frequency(self) -> float:
        """Peak wave frequency 2π/Tp [rad/s]."""
        return 2.0 * math.pi / self.tp


NATO_SEA_STATES: dict[int, tuple[float, float]] = {
    3: (0.88, 7.5),
    4: (1.88, 8.8),
    5: (3.25, 9.7),
    6: (5.0, 12.4),
    7: (7.5, 15.0),
}
"""NATO open-ocean sea states: number → (most probable Hs [m], modal period [s])."""


def nato_sea_state(number: int, hs: float | None = None, tp: float | None = None) -> SeaState:
    """The NATO preset for a sea-state number, optionally overriding Hs or Tp.

    Parameters
    ----------
    number : int
        Sea-state number, 3 to 7.
    hs, tp : float, optional
        Explicit significant height [m] or modal period [s] replacing the preset's.

    Returns
    -------
    SeaState
        The sea state.
    """
    if number not in NATO_SEA_STATES:
        allowed = ", ".join(str(k) for k in sorted(NATO_SEA_STATES))
        raise InputError("sea_state", f"unknown sea state {number!r}; allowed: {allowed}")
    preset_hs, preset_tp = NATO_SEA_STATES[number]
    return SeaState(hs=preset_hs if hs is None else hs, tp=preset_tp if tp is None else tp, number=number)


def modal_period_from_mean_period(t1: float) -> float:
    """Modal period T0 of the two-parameter spectrum with mean period T1 = 2π m0/m1.

    Parameters
    ----------
    t1 : float
        Mean period [s].

    Returns
    -------
    float
        Modal period [s] (T0 ≈ 1.296 T1).
    """
    return t1 / _T1_OVER_T0


def modal_period_from_zero_crossing_period(tz: float) -> float:
    """Modal period T0 of the two-parameter spectrum with zero-crossing period Tz = 2π√(m0/m2).

    Parameters
    ----------
    tz : float
        Zero-up-crossing period [s].

    Returns
    -------
    float
        Modal period [s] (T0 ≈ 1.406 Tz).
    """
    return tz / _TZ_OVER_T0


def _positive_omega(omega: np.ndarray) -> np.ndarray:
    w = np.asarray(omega, dtype=float)
    if np.any(~np.isfinite(w)) or np.any(w < 0):
        raise InputError("omega", "wave frequencies must be finite and >= 0 rad/s")
    return w


class _SeaSpectrum(ABC):
    """A wave spectrum of one sea state: S(ω) [m² s/rad], zero at ω = 0.

    Parameters
    ----------
    sea_state : SeaState
        Hs and modal (peak) period.
    """

    def __init__(self, sea_state: SeaState) -> None:
        self.sea_state = sea_state

    @property
    def hs(self) -> float:
        """Significant wave height [m]."""
        return self.sea_state.hs

    @property
    def tp(self) -> float:
        """Modal (peak) period [s]."""
        return self.sea_state.tp

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        """Spectral density [m² s/rad] at wave frequencies ``omega`` [rad/s]."""
        w = _positive_omega(omega)
        out = np.zeros_like(w)
        pos = w > 0
        out[pos] = self._density(w[pos])
        return out

    @abstractmethod
    def _density(self, w: np.ndarray) -> np.ndarray:
        """S at strictly positive frequencies (the spectrum's formula)."""


class ITTCSpectrum(_SeaSpectrum):
    """ITTC / Bretschneider two-parameter spectrum S(ω) = A ω⁻⁵ exp(−B ω⁻⁴).

    A = 487 Hs²/T0⁴, B = 1949/T0⁴ with modal period T0 (SPEC §4).

    Parameters
    ----------
    sea_state : SeaState
        Hs and modal period.
    """

    name = "ittc"

    def _density(self, w: np.ndarray) -> np.ndarray:
        a = _A_COEFF * self.hs**2 / self.tp**4
        b = _B_COEFF / self.tp**4
        return a * w ** -5 * np.exp(-b * w ** -4)


class JONSWAPSpectrum(_SeaSpectrum):
    """JONSWAP spectrum normalised to the given Hs.

    S(ω) = α ω⁻⁵ exp(−1.25 (ωp/ω)⁴) γ^r, r = exp(−(ω−ωp)²/(2σ²ωp²)),
    σ = 0.07 for ω ≤ ωp and 0.09 above; α is chosen so that 4√m0 = Hs.

    Parameters
    ----------
    sea_state : SeaState
        Hs and peak period.
    gamma : float
        Peak enhancement factor, 1 to 7 (default 3.3).
    """

    name = "jonswap"

    def __init__(self, sea_state: SeaState, gamma: float = 3.3) -> None:
        require_range("gamma", gamma, 1.0, 7.0)
        super().__init__(sea_state)
        self.gamma = float(gamma)
        self._alpha = 1.0
        self._alpha = sea_state.hs**2 / 16.0 / _zeroth_moment(self, sea_state.peak_frequency)

    def _density(self, w: np.ndarray) -> np.ndarray:
        wp = self.sea_state.peak_frequency
        sigma = np.where(w <= wp, 0.07, 0.09)
        r = np.exp(-((w - wp) ** 2) / (2.0 * sigma**2 * wp**2))
        return self._alpha * w**-5 * np.exp(-1.25 * (wp / w) ** 4) * self.gamma**r


def _zeroth_moment(spectrum, peak_frequency: float) -> float:
    """m0 by quadrature on a grid wide enough for the ω⁻⁵ tail (relative error < 1e-6)."""
    w = np.linspace(0.05 * peak_frequency, 40.0 * peak_frequency, 40001)
    return float(np.trapezoid(spectrum(w), w))


SPECTRA = {"ittc": ITTCSpectrum, "jonswap": JONSWAPSpectrum}
"""Spectrum classes by the name used at the CLI."""


def make_spectrum(name: str, sea_state: SeaState):
    """Build a spectrum by its CLI name.

    Parameters
    ----------
    name : str
        ``"ittc"`` (two-parameter Bretschneider) or ``"jonswap"``.
    sea_state : SeaState
        Hs and modal period.

    Returns
    -------
    ITTCSpectrum or JONSWAPSpectrum
        The spectrum, callable on wave frequencies.
    """
    try:
        cls = SPECTRA[name.lower()]
    except KeyError:
        raise InputError("spectrum", f"unknown spectrum {name!r}; allowed: {', '.join(SPECTRA)}") from None
    return cls(sea_state)


def spectral_moment(spectrum, order: int, omega: np.ndarray) -> float:
    """n-th spectral moment ∫ ωⁿ S(ω) dω on the given grid (trapezoidal rule).

    Parameters
    ----------
    spectrum : callable
        S(ω).
    order : int
        Moment order n.
    omega : ndarray
        Integration grid [rad/s].

    Returns
    -------
    float
        The moment.
    """
    w = np.asarray(omega, dtype=float)
    return float(np.trapezoid(w**order * spectrum(w), w))
