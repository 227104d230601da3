"""Seeded random-phase irregular waves as seen from the moving ship (SPEC §4).

The record is synthesised on a uniform grid of **encounter** frequencies with
spacing Δω_e = 2π/T_record, so the realisation's own period equals the record
length: there is no artificial repeat inside the record, and its variance equals
the spectrum's (to the truncation of the band). Each component carries the wave
frequency it comes from, so that excitation forces can be looked up at ω.

Complex amplitudes follow Capytaine's convention: η(t) = Re Σ c_k e^{−iω_e,k t}.
Sums over components are done with a real inverse FFT, O(N log N).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import GRAVITY
from ..errors import InputError, require_range
from .encounter import encounter_spectrum, wave_frequency

__all__ = ["WaveComponents", "random_phase_components", "synthesise"]


@dataclass(frozen=True)
class WaveComponents:
    """Harmonic components of an irregular sea in the encounter domain.

    Parameters
    ----------
    bins : ndarray of int
        Index k of each component on the encounter grid ω_e = k Δω_e.
    d_omega_e : float
        Encounter-frequency spacing [rad/s].
    omega : ndarray
        Wave (absolute) frequency of each component [rad/s].
    encounter_omega : ndarray
        Encounter frequency of each component [rad/s].
    amplitude : ndarray
        Complex amplitude c_k [m] of the elevation at the origin (phase included).
    speed : float
        Forward speed [m/s] of the mapping.
    """

    bins: np.ndarray
    d_omega_e: float
    omega: np.ndarray
    encounter_omega: np.ndarray
    amplitude: np.ndarray
    speed: float

    @property
    def variance(self) -> float:
        """Variance of the elevation Σ|c_k|²/2 [m²]."""
        return float(0.5 * np.sum(np.abs(self.amplitude) ** 2))

    @property
    def period(self) -> float:
        """Repeat period of the realisation 2π/Δω_e [s]."""
        return 2.0 * np.pi / self.d_omega_e


def random_phase_components(spectrum, speed: float, duration: float, seed: int,
                            omega_min: float, omega_max: float, *,
                            random_amplitudes: bool = False, g: float = GRAVITY) -> WaveComponents:
    """Draw a seeded random-phase realisation of a head sea.

    Parameters
    ----------
    spectrum : callable
        Wave spectrum S(ω) [m² s/rad].
    speed : float
        Forward speed [m/s], ≥ 0.
    duration : float
        Record length [s]; it is also the realisation's period.
    seed : int
        Seed of the phases (and amplitudes).
    omega_min, omega_max : float
        Band of wave frequencies kept [rad/s] (e.g. the range of the hydrodynamic data).
    random_amplitudes : bool
        If True, amplitudes are Rayleigh distributed (a Gaussian process per
        frequency); if False (default) they are deterministic √(2 S_e Δω_e),
        which reproduces the spectrum's variance exactly over the record.
    g : float
        Gravity [m/s²].

    Returns
    -------
    WaveComponents
        The components.
    """
    require_range("duration", duration, 0.0, None, low_inclusive=False, unit="s")
    require_range("speed", speed, 0.0, None, unit="m/s")
    if not 0.0 < omega_min < omega_max:
        raise InputError("omega_min/omega_max", f"need 0 < omega_min < omega_max, got {omega_min}, {omega_max}")
    d_we = 2.0 * np.pi / duration
    we_min = omega_min + omega_min**2 * speed / g
    we_max = omega_max + omega_max**2 * speed / g
    bins = np.arange(max(1, int(np.ceil(we_min / d_we))), int(np.floor(we_max / d_we)) + 1)
    we = bins * d_we
    w = wave_frequency(we, speed, g)
    density = encounter_spectrum(spectrum, we, speed, g)
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=we.shape)
    modulus = np.sqrt(2.0 * density * d_we)
    if random_amplitudes:
        # |c| Rayleigh with E|c|² = 2 S Δω: the sum is then a Gaussian process.
        modulus = modulus * np.sqrt(rng.exponential(1.0, size=we.shape))
    return WaveComponents(bins=bins, d_omega_e=d_we, omega=w, encounter_omega=we,
                          amplitude=modulus * np.exp(1j * phase), speed=float(speed))


def synthesise(components: WaveComponents, transfer: np.ndarray | None, dt: float, n_samples: int) -> np.ndarray:
    """Time series Re Σ c_k H_k e^{−iω_e,k t} at t = 0, dt, …, (n−1)dt.

    Parameters
    ----------
    components : WaveComponents
        Wave components.
    transfer : ndarray or None
        Complex transfer per component, shape (n_components,) or (n_components, m)
        (e.g. excitation force per unit amplitude); None for the elevation itself.
    dt : float
        Time step [s]; the grid must divide the realisation's period.
    n_samples : int
        Number of samples (≤ period/dt).

    Returns
    -------
    ndarray, shape (n_samples,) or (n_samples, m)
        The real time series.
    """
    n_fft = int(round(components.period / dt))
    if abs(n_fft * dt - components.period) > 1e-9 * components.period:
        raise InputError("dt", f"time step {dt} s must divide the record length {components.period} s")
    if n_samples > n_fft:
        raise InputError("n_samples", f"at most {n_fft} samples fit in one period")
    if components.bins.size and components.bins.max() >= n_fft // 2:
        raise InputError("dt", f"time step {dt} s is too coarse for encounter frequencies up to "
                         f"{components.encounter_omega.max():.3g} rad/s (Nyquist {np.pi / dt:.3g} rad/s)")
    coeff = components.amplitude if transfer is None else components.amplitude[:, None] * np.asarray(transfer).reshape(
        len(components.amplitude), -1)
    coeff = coeff.reshape(len(components.amplitude), -1)
    spectrum = np.zeros((n_fft // 2 + 1, coeff.shape[1]), dtype=complex)
    # Re(c e^{-iωt}) = Re(conj(c) e^{+iωt}); irfft(X)[n] = (1/N)(X0 + 2 Re Σ X_k e^{2πikn/N}).
    spectrum[components.bins, :] = np.conj(coeff)
    series = np.fft.irfft(spectrum, n=n_fft, axis=0)[:n_samples] * (n_fft / 2.0)
    return series[:, 0] if transfer is None or np.ndim(transfer) == 1 else series
