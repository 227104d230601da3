"""Salvesen–Tuck–Faltinsen (1970) forward-speed corrections for heave and pitch.

Zero-speed coefficients A⁰, B⁰ at the encounter frequency ω_e (here from a 3-D
zero-speed BEM instead of strips) are corrected for a forward speed U, head
seas, following STF's Table 1 without the transom terms. STF's axes are ours:
x forward, z up, pitch positive bow down, so that the sectional coupling is
−∫ξ a33 dξ and heave at x is ξ3 − x ξ5. All matrices here are indexed
``[k, j]`` = force in dof k due to motion of dof j, (0 = heave, 1 = pitch):

====  ===================================  ===================================
kj    added mass                            damping
====  ===================================  ===================================
33    A33⁰                                  B33⁰
35    A35⁰ − U/ω_e² · B33⁰                  B35⁰ + U · A33⁰
53    A53⁰ + U/ω_e² · B33⁰                  B53⁰ − U · A33⁰
55    A55⁰ + U²/ω_e² · A33⁰                 B55⁰ + U²/ω_e² · B33⁰
====  ===================================  ===================================

The coefficients are real time-domain coefficients, so these relations do not
depend on the complex time convention.

Excitation (STF's F_j = F_j^I + F_j^D): the Froude–Krylov part depends only on
the incident wave (wavenumber k = ω²/g), not on U, and is taken from the
zero-speed BEM at the wave frequency ω. The diffraction part is STF's: the
incident wave of frequency ω scattered with the radiation potential of the
*encounter* frequency, in Haskind form on the hull panels,

    F_kᴰ(ω, U) = iωρ ∫ ψ_k(ω_e) ∂φ0(ω)/∂n dS     (k = heave, pitch; e^{−iωt}),

with ψ_k the zero-speed radiation potential per unit normal velocity, plus
STF's speed term on the pitch moment. STF write that term −U/(iω_e)·F3ᴰ for
e^{+iωt}; conjugating to Capytaine's e^{−iωt} gives ``F5ᴰ += U/(iω_e) · F3ᴰ``.
At U = 0 the Haskind form equals the directly computed diffraction force
(Green's second identity), which the tests check.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, require_range

__all__ = ["stf_diffraction", "stf_excitation", "stf_radiation"]


def _check_frequency(encounter_omega: np.ndarray) -> np.ndarray:
    we = np.asarray(encounter_omega, dtype=float)
    if np.any(~np.isfinite(we)) or np.any(we <= 0.0):
        raise InputError("encounter_omega", "must be finite and > 0 rad/s")
    return we


def stf_radiation(added_mass0: np.ndarray, damping0: np.ndarray, encounter_omega: np.ndarray,
                  forward_speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Apply the STF forward-speed terms to zero-speed added mass and damping.

    Parameters
    ----------
    added_mass0, damping0 : ndarray, shape (n, 2, 2)
        Zero-speed A⁰, B⁰ at the encounter frequencies, indexed ``[.., k, j]``.
    encounter_omega : ndarray, shape (n,)
        Encounter frequencies ω_e [rad/s] (> 0).
    forward_speed : float
        Ship speed U [m/s] (≥ 0).

    Returns
    -------
    added_mass, damping : ndarray, shape (n, 2, 2)
        Coefficients at speed U, indexed ``[.., k, j]``.
    """
    u = require_range("forward_speed", forward_speed, 0.0, None, unit="m/s")
    we = _check_frequency(encounter_omega)
    a0 = np.asarray(added_mass0, dtype=float)
    b0 = np.asarray(damping0, dtype=float)
    a33, b33 = a0[:, 0, 0], b0[:, 0, 0]
    a = a0.copy()
    b = b0.copy()
    a[:, 0, 1] -= u / we**2 * b33
    a[:, 1, 0] += u / we**2 * b33
    a[:, 1, 1] += u**2 / we**2 * a33
    b[:, 0, 1] += u * a33
    b[:, 1, 0] -= u * a33
    b[:, 1, 1] += u**2 / we**2 * b33
    return a, b


def stf_excitation(froude_krylov: np.ndarray, diffraction: np.ndarray, encounter_omega: np.ndarray,
                   forward_speed: float) -> np.ndarray:
    """Wave excitation at speed U from zero-speed Froude–Krylov and diffraction forces.

    Parameters
    ----------
    froude_krylov, diffraction : ndarray, complex, shape (n, 2)
        Zero-speed [heave, pitch] forces per unit wave amplitude at the wave
        frequencies (Capytaine's e^{−iωt} convention).
    encounter_omega : ndarray, shape (n,)
        Encounter frequencies of those wave frequencies at speed U [rad/s].
    forward_speed : float
        Ship speed U [m/s].

    Returns
    -------
    ndarray, complex, shape (n, 2)
        Total excitation ``[F3, F5]`` at speed U.
    """
    u = require_range("forward_speed", forward_speed, 0.0, None, unit="m/s")
    we = _check_frequency(encounter_omega)
    fk = np.asarray(froude_krylov, dtype=complex)
    fd = np.asarray(diffraction, dtype=complex)
    total = fk + fd
    total[:, 1] += u / (1j * we) * fd[:, 0]
    return total


def stf_diffraction(potentials: np.ndarray, incident_normal_velocity: np.ndarray, face_areas: np.ndarray,
                    omega: np.ndarray, rho: float) -> np.ndarray:
    """Diffraction force from radiation potentials in Haskind form, before the pitch speed term.

    Parameters
    ----------
    potentials : ndarray, complex, shape (n, 2, n_faces)
        ψ_k (per unit normal velocity) at the encounter frequency of each wave frequency.
    incident_normal_velocity : ndarray, complex, shape (n, n_faces)
        ∂φ0/∂n of the unit incident wave at each wave frequency.
    face_areas : ndarray, shape (n_faces,)
        Panel areas [m²].
    omega : ndarray, shape (n,)
        Wave frequencies ω [rad/s].
    rho : float
        Water density [kg/m³].

    Returns
    -------
    ndarray, complex, shape (n, 2)
        ``iωρ Σ ψ_k ∂φ0/∂n ΔS`` for k = heave, pitch.
    """
    w = np.asarray(omega, dtype=float)
    integral = np.einsum("nkf,nf,f->nk", np.asarray(potentials), np.asarray(incident_normal_velocity),
                         np.asarray(face_areas, dtype=float))
    return 1j * w[:, None] * float(rho) * integral
