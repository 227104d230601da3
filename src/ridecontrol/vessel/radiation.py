"""Radiation forces as a fitted, stable state-space system (Cummins' equation).

Cummins (1962) writes the radiation force of a body moving with velocity ξ̇ as
``−A∞ ξ̈ − ∫K(t−τ) ξ̇(τ) dτ``. At forward speed the Salvesen–Tuck–Faltinsen terms
of the data (docs/hydrodynamics.md) add parts that do not vanish at high
frequency (``B35 ∋ U A33⁰``) or grow at low frequency (``A55 ∋ U²/ω² A33⁰``).
Each coupling kj is therefore identified as the velocity-to-force transfer

    H_kj(s) = s·e + d + c/s + Σ_i r_i / (s − p_i),     H(jω) = B(ω) + jω A(ω),

so that ``B(ω) = d + Re K(jω)`` and ``A(ω) = e − c/ω² + Im K(jω)/ω``: ``e`` is
A∞(U), ``d`` a constant damping (B∞, e.g. ±U A∞33 in 35/53), ``c`` a constant
stiffness-like term (−U² A33⁰(0) in 55) and ``K(s)`` the strictly proper,
stable memory part whose impulse response is the retardation function K(t).

Identification follows Perez & Fossen's frequency-domain method (2009) with
the poles found by vector fitting (Gustavsen & Semlyen 1999): a linear
least-squares fit of ``σ(s)H(s)`` with the poles relocated to the zeros of
σ(s) until they settle, unstable poles reflected into the left half plane,
then a last linear fit of the residues and constants. The weights make the
error of A and of B relative to each one's peak (the acceptance test). The
order is the smallest that meets the tolerance; the checks of the MSS FDI
toolbox are reported by :func:`fit_report`.
"""

from __future__ import annotations

import hashlib
import os
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

__all__ = ["ACCEPTANCE", "CACHE_VERSION", "COUPLINGS", "FIT_TOLERANCE", "MAX_ORDER", "MIN_POLE_BAND_RATIO",
           "MIN_POLE_DAMPING", "CouplingFit", "RadiationModel", "cache_directory", "cached_fit_radiation",
           "coupling_label", "data_digest", "fit_coupling", "fit_radiation", "passivity_margin", "relative_errors",
           "select_coupling_fit"]


@dataclass(frozen=True)
class CouplingFit:
    """Fitted velocity-to-force transfer of one radiation coupling.

    Parameters
    ----------
    poles : ndarray, complex
        Poles p_i of the memory part; complex ones come in conjugate pairs.
    residues : ndarray, complex
        Residues r_i (conjugate pairs for conjugate poles).
    added_mass_inf : float
        e = A∞ of this coupling at this speed [kg, kg m, kg m²].
    damping_inf : float
        d: constant damping part [N s/m, N s, N m s].
    stiffness : float
        c: constant stiffness-like part (force = c ξ_j enters like hydrostatics) [N/m, N, N m].
    """

    poles: np.ndarray
    residues: np.ndarray
    added_mass_inf: float
    damping_inf: float
    stiffness: float

    @property
    def order(self) -> int:
        """Number of states of the memory part."""
        return int(len(self.poles))

    def memory(self, omega: np.ndarray) -> np.ndarray:
        """K(jω) = Σ r_i/(jω − p_i) of the memory part.

        Parameters
        ----------
        omega : ndarray
            Frequencies [rad/s].

        Returns
        -------
        ndarray, complex
            K(jω).
        """
        s = 1j * np.asarray(omega, dtype=float)[:, None]
        return np.sum(self.residues / (s - self.poles), axis=1)

    def coefficients(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Added mass A(ω) and damping B(ω) of the fitted model.

        Parameters
        ----------
        omega : ndarray
            Encounter frequencies [rad/s], > 0.

        Returns
        -------
        added_mass, damping : ndarray
            A(ω) and B(ω).
        """
        w = np.asarray(omega, dtype=float)
        k = self.memory(w)
        return self.added_mass_inf - self.stiffness / w**2 + k.imag / w, self.damping_inf + k.real

    def retardation(self, time: np.ndarray) -> np.ndarray:
        """Impulse response K(t) = Σ r_i e^{p_i t} of the memory part.

        Parameters
        ----------
        time : ndarray
            Times [s], ≥ 0.

        Returns
        -------
        ndarray
            K(t) (real).
        """
        t = np.asarray(time, dtype=float)[:, None]
        return np.real(np.sum(self.residues * np.exp(self.poles * t), axis=1))

    def realisation(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Real state-space form (A_r, b_r, c_r) of the memory part: K(s) = c_r (sI − A_r)⁻¹ b_r.

        Returns
        -------
        a, b, c : ndarray
            Shapes (n, n), (n,), (n,): a block for each real pole and a 2×2
            block ``[[σ, ω], [−ω, σ]]`` for each pair σ ± jω.
        """
        n = self.order
        a, b, c = np.zeros((n, n)), np.zeros(n), np.zeros(n)
        i = 0
        for p, r in zip(self.poles, self.residues):
            if abs(p.imag) == 0.0:
                a[i, i], b[i], c[i] = p.real, 1.0, r.real
                i += 1
            elif p.imag > 0:
                # r/(s−p) + r̄/(s−p̄) = c (sI − A)⁻¹ b with b = [2, 0], c = [Re r, Im r].
                a[i:i + 2, i:i + 2] = [[p.real, p.imag], [-p.imag, p.real]]
                b[i:i + 2] = [2.0, 0.0]
                c[i:i + 2] = [r.real, r.imag]
                i += 2
        return a, b, c


def _basis(s: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """Real basis functions of the memory part: one column per real pole, two per conjugate pair."""
    cols = []
    for p in poles:
        if abs(p.imag) == 0.0:
            cols.append(1.0 / (s - p.real))
        elif p.imag > 0:
            cols.append(1.0 / (s - p) + 1.0 / (s - np.conj(p)))
            cols.append(1j / (s - p) - 1j / (s - np.conj(p)))
    return np.stack(cols, axis=1)


def _pole_matrix(poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real (A, b) whose resolvent spans the basis of :func:`_basis` (for the pole relocation)."""
    blocks, bs = [], []
    for p in poles:
        if abs(p.imag) == 0.0:
            blocks.append(np.array([[p.real]]))
            bs.append([1.0])
        elif p.imag > 0:
            blocks.append(np.array([[p.real, p.imag], [-p.imag, p.real]]))
            bs.append([2.0, 0.0])
    n = sum(b.shape[0] for b in blocks)
    a = np.zeros((n, n))
    i = 0
    for blk in blocks:
        m = blk.shape[0]
        a[i:i + m, i:i + m] = blk
        i += m
    return a, np.concatenate(bs)


def _constant_columns(s: np.ndarray, terms: tuple[bool, bool]) -> np.ndarray:
    """Columns of e·s (always), d (if terms[0]) and c/s (if terms[1])."""
    cols = [s] + ([np.ones_like(s)] if terms[0] else []) + ([1.0 / s] if terms[1] else [])
    return np.stack(cols, axis=1)


def _weighted_rows(matrix: np.ndarray, w_re: np.ndarray, w_im: np.ndarray) -> np.ndarray:
    return np.concatenate([matrix.real * w_re[:, None], matrix.imag * w_im[:, None]], axis=0)


def _relocate(s, h, poles, w_re, w_im, terms: tuple[bool, bool]) -> np.ndarray:
    """One vector-fitting step: the zeros of σ(s) become the new (stable) poles."""
    phi = _basis(s, poles)
    const = _constant_columns(s, terms)
    lhs = np.concatenate([phi, const, -h[:, None] * phi], axis=1)
    rows = _weighted_rows(lhs, w_re, w_im)
    rhs = np.concatenate([h.real * w_re, h.imag * w_im])
    scale = np.linalg.norm(rows, axis=0)
    scale[scale == 0] = 1.0
    x = np.linalg.lstsq(rows / scale, rhs, rcond=None)[0] / scale
    sigma_res = x[phi.shape[1] + const.shape[1]:]
    a, b = _pole_matrix(poles)
    # σ(s) = 1 + c̃ (sI − A)⁻¹ b: its zeros are the eigenvalues of A − b c̃ (real basis: c̃ = [Re, Im]).
    c_tilde = _real_residue_row(poles, sigma_res)
    new = np.linalg.eigvals(a - np.outer(b, c_tilde))
    new = np.where(new.real > 0, -new.real + 1j * new.imag, new)
    new = np.where(new.real == 0, -1e-6 * np.abs(new) - 1e-9 + 1j * new.imag, new)
    return _canonical_poles(new)


def _real_residue_row(poles: np.ndarray, coeffs: np.ndarray) -> np.ndarray:
    """Map basis coefficients to the output row of the real pole matrix."""
    row, i = [], 0
    for p in poles:
        if abs(p.imag) == 0.0:
            row.append(coeffs[i])
            i += 1
        elif p.imag > 0:
            # basis (1/(s−p) + 1/(s−p̄)) x_i + (j/(s−p) − j/(s−p̄)) y_i ⇒ residue r = x + j y on p.
            row.extend([coeffs[i], coeffs[i + 1]])
            i += 2
    return np.asarray(row)


def _canonical_poles(poles: np.ndarray) -> np.ndarray:
    """Real poles and one of each conjugate pair (positive imaginary part), both sorted."""
    tol = 1e-9 * max(1.0, float(np.max(np.abs(poles))))
    real = np.sort(poles[np.abs(poles.imag) <= tol].real).astype(complex)
    upper = poles[poles.imag > tol]
    upper = upper[np.argsort(upper.imag)]
    return np.concatenate([real, upper])


def _final_fit(s, h, poles, w_re, w_im, terms: tuple[bool, bool], passive: bool = False) -> CouplingFit:
    """Residues and constants for fixed poles (linear least squares).

    With ``passive`` the damping of the fit is constrained to B(ω) ≥ 0 on a
    band three decades either side of the data (a small quadratic programme,
    solved by SLSQP from the unconstrained optimum).
    """
    phi = _basis(s, poles)
    const = _constant_columns(s, terms)
    rows = _weighted_rows(np.concatenate([phi, const], axis=1), w_re, w_im)
    rhs = np.concatenate([h.real * w_re, h.imag * w_im])
    scale = np.linalg.norm(rows, axis=0)
    scale[scale == 0] = 1.0
    x = np.linalg.lstsq(rows / scale, rhs, rcond=None)[0]
    fit = _pack_fit(x / scale, poles, phi.shape[1], terms)
    if passive and passivity_margin(fit, s.imag) < 0:
        x = _passive_solution(rows / scale, rhs, x, poles, terms, s.imag, scale)
        fit = _pack_fit(x / scale, poles, phi.shape[1], terms)
    return fit


def _passive_solution(rows, rhs, x0, poles, terms, omega, scale) -> np.ndarray:
    """Least squares with B_fit(ω) ≥ 0 on a wide band (scaled unknowns)."""
    band = np.concatenate([np.geomspace(omega.min() * 1e-3, omega.max() * 1e3, 200), omega])
    sb = 1j * band
    g = np.concatenate([_basis(sb, poles), _constant_columns(sb, terms)], axis=1).real / scale
    norm = np.linalg.norm(rows @ x0 - rhs) + np.linalg.norm(rhs)
    res = minimize(lambda x: float(np.sum((rows @ x - rhs) ** 2)) / norm**2, x0,
                   jac=lambda x: 2.0 * rows.T @ (rows @ x - rhs) / norm**2,
                   constraints=[{"type": "ineq", "fun": lambda x: g @ x, "jac": lambda x: g}],
                   method="SLSQP", options={"maxiter": 300, "ftol": 1e-14})
    return res.x


def _pack_fit(x: np.ndarray, poles: np.ndarray, n: int, terms: tuple[bool, bool]) -> CouplingFit:
    coeffs, extra = x[:n], list(x[n + 1:])
    e = x[n]
    d = extra.pop(0) if terms[0] else 0.0
    c = extra.pop(0) if terms[1] else 0.0
    all_poles, all_res, i = [], [], 0
    for p in poles:
        if abs(p.imag) == 0.0:
            all_poles.append(p.real + 0j)
            all_res.append(coeffs[i] + 0j)
            i += 1
        else:
            r = coeffs[i] + 1j * coeffs[i + 1]
            all_poles.extend([p, np.conj(p)])
            all_res.extend([r, np.conj(r)])
            i += 2
    return CouplingFit(poles=np.asarray(all_poles), residues=np.asarray(all_res), added_mass_inf=float(e),
                       damping_inf=float(d), stiffness=float(c))


def _starting_poles(omega: np.ndarray, order: int) -> np.ndarray:
    """Gustavsen's start: conjugate pairs −β/100 ± jβ, β log-spaced over the band (one real pole if odd)."""
    n_pairs = order // 2
    beta = np.geomspace(omega.min(), omega.max(), max(n_pairs, 1))[:n_pairs]
    poles = list(-beta / 100.0 + 1j * beta)
    if order % 2:
        poles.insert(0, -np.sqrt(omega.min() * omega.max()) + 0j)
    return np.asarray(poles, dtype=complex)


def fit_coupling(omega: np.ndarray, added_mass: np.ndarray, damping: np.ndarray, order: int, *,
                 with_damping: bool = True, with_stiffness: bool = True, passive: bool = False,
                 iterations: int = 30) -> CouplingFit:
    """Fit one coupling's A(ω), B(ω) with a memory part of the given order.

    Parameters
    ----------
    omega : ndarray
        Encounter frequencies [rad/s], > 0.
    added_mass, damping : ndarray
        A(ω) and B(ω) of the coupling.
    order : int
        Number of poles of the memory part (≥ 1).
    with_damping : bool
        Fit the constant damping d (otherwise d = 0).
    with_stiffness : bool
        Fit the constant c/s term (low-frequency growth of A like 1/ω²; otherwise c = 0).
    passive : bool
        Constrain B_fit(ω) ≥ 0 over a wide band (diagonal couplings).
    iterations : int
        Pole-relocation steps.

    Returns
    -------
    CouplingFit
        The fit.
    """
    w = np.asarray(omega, dtype=float)
    a, b = np.asarray(added_mass, dtype=float), np.asarray(damping, dtype=float)
    s = 1j * w
    h = b + 1j * w * a
    peak_a, peak_b = _peak(a), _peak(b)
    w_re = np.full_like(w, 1.0 / peak_b)
    w_im = 1.0 / (w * peak_a)
    terms = (with_damping, with_stiffness)
    poles = _starting_poles(w, order)
    for _ in range(iterations):
        new = _relocate(s, h, poles, w_re, w_im, terms)
        if new.shape == poles.shape and np.allclose(new, poles, rtol=1e-8, atol=0.0):
            poles = new
            break
        poles = new
    return _final_fit(s, h, poles, w_re, w_im, terms, passive)


def _peak(values: np.ndarray) -> float:
    peak = float(np.max(np.abs(values)))
    return peak if peak > 0 else 1.0


def relative_errors(fit: CouplingFit, omega: np.ndarray, added_mass: np.ndarray,
                    damping: np.ndarray) -> tuple[float, float]:
    """Max |A_fit − A| and |B_fit − B| over the data, each relative to that coefficient's peak |value|.

    Parameters
    ----------
    fit : CouplingFit
        The fit.
    omega, added_mass, damping : ndarray
        The data.

    Returns
    -------
    tuple of float
        (error of A, error of B), fractions of the peaks.
    """
    a_fit, b_fit = fit.coefficients(omega)
    return (float(np.max(np.abs(a_fit - added_mass)) / _peak(added_mass)),
            float(np.max(np.abs(b_fit - damping)) / _peak(damping)))


COUPLINGS: tuple[tuple[int, int], ...] = ((0, 0), (0, 1), (1, 0), (1, 1))
"""Couplings (k, j) = force in dof k due to motion of dof j, dofs (heave, pitch): 33, 35, 53, 55."""

FIT_TOLERANCE: float = 0.025
"""Order selection: the smallest order whose max error of A and B is below this fraction of the peak."""

ACCEPTANCE: float = 0.03
"""Max error (fraction of each coefficient's peak) above which a fit is reported as not reproducing the data."""

MIN_POLE_DAMPING: float = 0.05
"""Smallest damping ratio −Re p/|p| accepted for a memory pole: a radiation kernel does not ring, so a lightly
damped pole pair is an artefact of fitting a kink in the data (e.g. the BEM high-frequency blend)."""

MIN_POLE_BAND_RATIO: float = 0.1
"""Smallest memory-pole modulus accepted, as a fraction of the lowest data frequency: a pole far below the
band is not determined by the data (it appears in fits of perturbed, non-causal data as a near-integrator)."""

MAX_ORDER: int = 12
"""Largest memory order tried per coupling."""


def coupling_label(k: int, j: int) -> str:
    """Paper notation of a coupling, e.g. ``"35"`` for (0, 1).

    Parameters
    ----------
    k, j : int
        Influenced and radiating dof (0 heave, 1 pitch).

    Returns
    -------
    str
        The label.
    """
    return f"{2 * k + 3}{2 * j + 3}"


@dataclass(frozen=True)
class RadiationModel:
    """The fitted radiation system of the four heave/pitch couplings at one speed.

    Parameters
    ----------
    speed : float
        Forward speed [m/s].
    fits : tuple of CouplingFit
        Fits of the couplings in :data:`COUPLINGS` order.
    """

    speed: float
    fits: tuple[CouplingFit, ...]

    def fit_of(self, k: int, j: int) -> CouplingFit:
        """The fit of coupling (k, j).

        Parameters
        ----------
        k, j : int
            Influenced and radiating dof.

        Returns
        -------
        CouplingFit
            Its fit.
        """
        return self.fits[COUPLINGS.index((k, j))]

    def _matrix(self, attribute: str) -> np.ndarray:
        m = np.zeros((2, 2))
        for (k, j), fit in zip(COUPLINGS, self.fits):
            m[k, j] = getattr(fit, attribute)
        return m

    @property
    def added_mass_inf(self) -> np.ndarray:
        """A∞(U), 2×2 [k, j]."""
        return self._matrix("added_mass_inf")

    @property
    def damping_inf(self) -> np.ndarray:
        """Constant damping part, 2×2 [k, j]."""
        return self._matrix("damping_inf")

    @property
    def stiffness(self) -> np.ndarray:
        """Constant stiffness-like part, 2×2 [k, j] (adds to the hydrostatic restoring)."""
        return self._matrix("stiffness")

    @property
    def n_states(self) -> int:
        """Number of memory states."""
        return sum(f.order for f in self.fits)

    def memory_statespace(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """State space of the memory force μ = K(s) ξ̇: ``x_r' = A x_r + B ξ̇``, ``μ = C x_r``.

        Returns
        -------
        a : ndarray, shape (n, n)
        b : ndarray, shape (n, 2)
        c : ndarray, shape (2, n)
        """
        n = self.n_states
        a, b, c = np.zeros((n, n)), np.zeros((n, 2)), np.zeros((2, n))
        i = 0
        for (k, j), fit in zip(COUPLINGS, self.fits):
            ak, bk, ck = fit.realisation()
            m = fit.order
            a[i:i + m, i:i + m] = ak
            b[i:i + m, j] = bk
            c[k, i:i + m] = ck
            i += m
        return a, b, c

    def coefficients(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A(ω) and B(ω) of the fitted model, shape (n, 2, 2) each, indexed [.., k, j].

        Parameters
        ----------
        omega : ndarray
            Encounter frequencies [rad/s].

        Returns
        -------
        added_mass, damping : ndarray
        """
        w = np.asarray(omega, dtype=float)
        a, b = np.zeros((w.size, 2, 2)), np.zeros((w.size, 2, 2))
        for (k, j), fit in zip(COUPLINGS, self.fits):
            a[:, k, j], b[:, k, j] = fit.coefficients(w)
        return a, b


def passivity_margin(fit: CouplingFit, omega: np.ndarray) -> float:
    """min over a wide band of B_fit(ω), relative to the peak of |B_fit| on that band.

    The band spans three decades below and above the data (plus the data
    frequencies), where a diagonal coupling must dissipate: B(ω) ≥ 0.

    Parameters
    ----------
    fit : CouplingFit
        A diagonal coupling's fit.
    omega : ndarray
        The data frequencies [rad/s].

    Returns
    -------
    float
        ≥ 0 when passive.
    """
    w = np.concatenate([np.geomspace(omega.min() * 1e-3, omega.max() * 1e3, 3000), omega])
    b = fit.coefficients(w)[1]
    return float(b.min() / _peak(b))


def select_coupling_fit(omega: np.ndarray, added_mass: np.ndarray, damping: np.ndarray, *, diagonal: bool,
                        moving: bool, tolerance: float = FIT_TOLERANCE, max_order: int = MAX_ORDER,
                        min_order: int = 2, first_acceptable: bool = False) -> CouplingFit:
    """The lowest-order stable (and, on the diagonal, passive) fit within the tolerance.

    Constant terms follow Cummins' form: at zero speed there is no constant
    damping nor stiffness term; at speed the cross couplings carry a constant
    damping (STF's ±U A33), every coupling may carry a stiffness term, and the
    diagonal damping tends to zero at high frequency (d = 0).

    Parameters
    ----------
    omega, added_mass, damping : ndarray
        Encounter frequencies [rad/s] and the coupling's A(ω), B(ω).
    diagonal : bool
        Whether this is a diagonal (33 or 55) coupling.
    moving : bool
        Whether the speed is > 0.
    tolerance : float
        Target max error, fraction of each coefficient's peak.
    max_order : int
        Largest order tried.
    min_order : int
        Smallest order tried.
    first_acceptable : bool
        Return the first stable (and passive) fit from ``min_order`` up, whatever its error
        (perturbed data: keep the nominal order unless it cannot be stable).

    Returns
    -------
    CouplingFit
        The chosen fit (the best acceptable one tried if none meets the tolerance;
        a :class:`RuntimeWarning` then says so: data that no causal, stable system
        reproduces, e.g. A and B not Kramers–Kronig consistent).
    """
    best, best_err = None, np.inf
    ringing, ringing_err = None, np.inf  # stable and passive, but with a lightly damped or out-of-band pole
    least_active, least_margin = None, -np.inf  # stable, the diagonal's B_fit least negative
    for order in range(min_order, max_order + 1, 2):
        fit = fit_coupling(omega, added_mass, damping, order, with_damping=moving and not diagonal,
                           with_stiffness=moving, passive=diagonal)
        if np.any(fit.poles.real >= 0):
            continue
        margin = passivity_margin(fit, omega) if diagonal else 0.0
        if margin < -1e-6:
            if margin > least_margin:
                least_active, least_margin = fit, margin
            continue
        if (np.min(-fit.poles.real / np.abs(fit.poles)) < MIN_POLE_DAMPING
                or np.min(np.abs(fit.poles)) < MIN_POLE_BAND_RATIO * omega.min()):
            err = max(relative_errors(fit, omega, added_mass, damping))
            if err < ringing_err:
                ringing, ringing_err = fit, err
            continue
        err = max(relative_errors(fit, omega, added_mass, damping))
        if err < best_err:
            best, best_err = fit, err
        if err <= tolerance or first_acceptable:
            break
    if best is None:
        best, best_err = ringing, ringing_err
    if best is None and least_active is not None:
        warnings.warn(f"no passive radiation fit up to order {max_order}: using one with min B_fit = "
                      f"{least_margin:.2g} × peak", RuntimeWarning, stacklevel=3)
        best, best_err = least_active, max(relative_errors(least_active, omega, added_mass, damping))
    if best is None:
        raise ValueError(f"no stable radiation fit found up to order {max_order}")
    if best_err > ACCEPTANCE:
        warnings.warn(f"radiation fit error {100 * best_err:.1f} % of the peak (> {100 * ACCEPTANCE:g} %) up to "
                      f"order {max_order}: the data are not reproduced by a causal, stable system "
                      "(check that A(ω) and B(ω) are Kramers–Kronig consistent)", RuntimeWarning, stacklevel=3)
    return best


def fit_radiation(encounter_omega: np.ndarray, added_mass: np.ndarray, damping: np.ndarray,
                  speed: float, orders: tuple[int, ...] | None = None) -> RadiationModel:
    """Fit every heave/pitch coupling at one speed.

    Parameters
    ----------
    encounter_omega : ndarray, shape (n,)
        Encounter frequencies [rad/s] of the data.
    added_mass, damping : ndarray, shape (n, 2, 2)
        A(ω_e) and B(ω_e) indexed [.., k, j].
    speed : float
        Forward speed [m/s].
    orders : tuple of int, optional
        Memory order per coupling to start from and keep if it gives a stable (passive)
        fit (e.g. a nominal fit's, for perturbed data); default: the lowest order
        within :data:`FIT_TOLERANCE`.

    Returns
    -------
    RadiationModel
        The fitted system.
    """
    order = np.argsort(encounter_omega)
    w = np.asarray(encounter_omega, dtype=float)[order]
    a, b = np.asarray(added_mass)[order], np.asarray(damping)[order]
    starts = [2] * len(COUPLINGS) if orders is None else list(orders)
    fits = tuple(select_coupling_fit(w, a[:, k, j], b[:, k, j], diagonal=k == j, moving=speed > 0,
                                     min_order=start, first_acceptable=orders is not None)
                 for (k, j), start in zip(COUPLINGS, starts))
    return RadiationModel(speed=float(speed), fits=fits)


CACHE_VERSION: str = "radiation-fit-4"
"""Changes whenever the fitting method changes, so that old cache entries are not reused."""


def cache_directory() -> Path:
    """Folder of cached fits: ``$RIDECONTROL_CACHE/radiation`` or ``~/.cache/ridecontrol/radiation``.

    Returns
    -------
    pathlib.Path
        The folder (not created).
    """
    root = os.environ.get("RIDECONTROL_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "ridecontrol")
    return Path(root) / "radiation"


def data_digest(encounter_omega: np.ndarray, added_mass: np.ndarray, damping: np.ndarray, speed: float) -> str:
    """SHA-256 of the data a fit depends on (content key of the cache).

    Parameters
    ----------
    encounter_omega, added_mass, damping : ndarray
        The data passed to :func:`fit_radiation`.
    speed : float
        Forward speed [m/s].

    Returns
    -------
    str
        Hex digest.
    """
    h = hashlib.sha256(CACHE_VERSION.encode())
    for arr in (encounter_omega, added_mass, damping, np.array([speed])):
        h.update(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
    return h.hexdigest()


def _save(model: RadiationModel, path: Path) -> None:
    fields = {"speed": np.array(model.speed), "orders": np.array([f.order for f in model.fits])}
    for i, f in enumerate(model.fits):
        fields[f"poles{i}"], fields[f"residues{i}"] = f.poles, f.residues
        fields[f"constants{i}"] = np.array([f.added_mass_inf, f.damping_inf, f.stiffness])
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
    np.savez(tmp, **fields)
    os.replace(tmp, path)


def _load(path: Path) -> RadiationModel:
    with np.load(path) as z:
        fits = tuple(CouplingFit(poles=z[f"poles{i}"], residues=z[f"residues{i}"],
                                 added_mass_inf=float(z[f"constants{i}"][0]), damping_inf=float(z[f"constants{i}"][1]),
                                 stiffness=float(z[f"constants{i}"][2])) for i in range(len(COUPLINGS)))
        return RadiationModel(speed=float(z["speed"]), fits=fits)


def cached_fit_radiation(encounter_omega: np.ndarray, added_mass: np.ndarray, damping: np.ndarray,
                         speed: float, directory: Path | None = None) -> RadiationModel:
    """:func:`fit_radiation`, read from the content-keyed cache when this data was fitted before.

    A cache that cannot be written (read-only home) is skipped silently: the
    fit is then recomputed, which costs a fraction of a second.

    Parameters
    ----------
    encounter_omega, added_mass, damping : ndarray
        As for :func:`fit_radiation`.
    speed : float
        Forward speed [m/s].
    directory : path-like, optional
        Cache folder (default :func:`cache_directory`).

    Returns
    -------
    RadiationModel
        The fit.
    """
    path = Path(directory or cache_directory()) / f"{data_digest(encounter_omega, added_mass, damping, speed)}.npz"
    if path.exists():
        try:
            return _load(path)
        except (OSError, KeyError, ValueError):
            pass  # a damaged entry is refitted and overwritten
    model = fit_radiation(encounter_omega, added_mass, damping, speed)
    try:
        _save(model, path)
    except OSError:
        pass
    return model
