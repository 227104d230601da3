"""Stable, minimum-phase rational fits of D scales, with automatic order selection.

A D–K iteration needs, for every uncertainty block, a real-rational transfer
function ``D(s)`` that is stable, minimum-phase and biproper (so that ``D`` and
``D⁻¹`` are both stable and proper) and whose magnitude on the imaginary axis
matches the scaling ``d(ω) > 0`` found by the μ upper bound.

Method (all linear algebra, no nonlinear optimisation):

1. **Minimum-phase phase.** A stable minimum-phase ``D`` has its phase fixed by its
   log-magnitude through Bode's gain–phase relation,
   ``φ(ω₀) = (1/π) ∫ (dL/du) ln coth(|u − u₀|/2) du`` with ``u = ln ω`` and
   ``L = ln|D|`` (Bode 1945; e.g. Skogestad & Postlethwaite 2005, eq. 2.3). It is
   evaluated by a convolution on a fine uniform grid in ``u``; outside the data
   range ``L`` is held constant (a biproper ``D`` flattens at both ends).
2. **Vector fitting** (Gustavsen & Semlyen 1999) of the complex data
   ``d(ω) e^{jφ(ω)}`` with ``n`` poles, relative weighting, real starting poles
   spread logarithmically over the data range; unstable poles are reflected at
   each pole-relocation step.
3. **Reflection.** Any remaining right-half-plane zero or pole is reflected in the
   imaginary axis (``z → −z̄``), which leaves ``|D(jω)|`` unchanged; the result is
   strictly stable and minimum-phase by construction and is realised as a cascade
   of first- and second-order biproper sections.
4. **Order selection.** Orders ``0, 1, …, max_order`` are tried in turn and the
   first whose weighted log-magnitude error ``max_k w_k |ln|D(jω_k)| − ln d_k|``
   is within ``tol`` is returned (else the best one found).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import control
import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.signal import fftconvolve

from ..errors import InputError
from ..fitting import pole_realisation, reflect_into_left_half_plane, relocate_poles, solve_residues

__all__ = ["DScaleFit", "fit_dscale", "minimum_phase_phase"]


@dataclass(frozen=True)
class DScaleFit:
    """A stable, minimum-phase, biproper rational fit of a D scale.

    Parameters
    ----------
    order : int
        McMillan degree.
    error : float
        Weighted peak log-magnitude error over the data (natural log; 0.05 ≈ 5 %).
    gain : float
        ``D(∞)`` (positive).
    zeros, poles : numpy.ndarray
        Zeros and poles of ``D`` (all with negative real parts).

    Attributes
    ----------
    system : control.StateSpace
        SISO ``D(s)`` (realised on first access, as a cascade of biproper sections).
    inverse : control.StateSpace
        SISO ``D(s)⁻¹`` (also stable: the zeros of ``D`` are in the open left half-plane).
    """

    order: int
    error: float
    gain: float
    zeros: np.ndarray
    poles: np.ndarray

    @functools.cached_property
    def system(self) -> control.StateSpace:
        """``D(s)`` in state space."""
        return _cascade(self.gain, self.zeros, self.poles)

    @functools.cached_property
    def inverse(self) -> control.StateSpace:
        """``D(s)⁻¹`` in state space."""
        return _cascade(1.0 / self.gain, self.poles, self.zeros)

    def magnitude(self, omega: np.ndarray) -> np.ndarray:
        """``|D(jω)|`` from the poles and zeros.

        Parameters
        ----------
        omega : array_like
            Frequencies, rad/s.

        Returns
        -------
        numpy.ndarray
            Magnitudes, same shape as ``omega``.
        """
        s = 1j * np.asarray(omega, dtype=float)[..., None]
        return self.gain * np.prod(np.abs(s - self.zeros), axis=-1) / np.prod(np.abs(s - self.poles), axis=-1)


def minimum_phase_phase(omega: np.ndarray, magnitude: np.ndarray, *, step: float = 0.005,
                        pad_decades: float = 4.0) -> np.ndarray:
    """Phase (rad) of the minimum-phase function with the given magnitude (Bode's relation).

    Parameters
    ----------
    omega : array_like, shape (k,)
        Strictly increasing positive frequencies, rad/s.
    magnitude : array_like, shape (k,)
        Positive magnitudes ``|D(jω)|``.
    step : float
        Grid step in ``ln ω`` used for the convolution.
    pad_decades : float
        Decades added at each end, over which the magnitude is held constant.

    Returns
    -------
    numpy.ndarray, shape (k,)
        Phase at ``omega``.
    """
    u_data = np.log(np.asarray(omega, dtype=float))
    L_data = np.log(np.asarray(magnitude, dtype=float))
    pad = pad_decades * np.log(10.0)
    u = np.arange(u_data[0] - pad, u_data[-1] + pad + step, step)
    # Shape-preserving cubic inside the data (a smooth slope), constant beyond the ends.
    L = PchipInterpolator(u_data, L_data, extrapolate=False)(u)
    L[u < u_data[0]] = L_data[0]
    L[u > u_data[-1]] = L_data[-1]
    slope = np.gradient(L, step)
    v = np.arange(-(u.size - 1), u.size) * step
    with np.errstate(divide="ignore"):
        kernel = np.log(1.0 / np.tanh(np.abs(v) / 2.0))
    # Cell average of the integrable log singularity at v = 0: ln(4/h) + 1.
    kernel[u.size - 1] = np.log(4.0 / step) + 1.0
    phase = _conv_same(slope, kernel, u.size)
    phase *= step / np.pi
    return np.interp(u_data, u, phase)


def _conv_same(slope: np.ndarray, kernel: np.ndarray, n: int) -> np.ndarray:
    """``out[i] = Σ_j slope[j] kernel[i − j + n − 1]`` via FFT."""
    full = fftconvolve(slope, kernel, mode="full")
    return full[n - 1: 2 * n - 1]


def _sort_conjugate(roots: np.ndarray) -> np.ndarray:
    """Roots ordered so that each complex root (positive imaginary part) is followed by its conjugate."""
    roots = np.asarray(roots, dtype=complex)
    out = []
    for r in sorted(roots, key=lambda z: (abs(z), -z.imag)):
        if abs(r.imag) <= 1e-10 * max(abs(r), 1e-300):
            out.append(complex(r.real, 0.0))
        elif r.imag > 0:
            out.extend([r, np.conj(r)])
    return np.array(out, dtype=complex)


def _vector_fit(s: np.ndarray, f: np.ndarray, weight: np.ndarray, order: int,
                iterations: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Vector fitting (:mod:`ridecontrol.fitting`): returns (poles, zeros, direct term) of a biproper fit."""
    w = np.abs(s.imag)
    poles = -np.logspace(np.log10(w.min()), np.log10(w.max()), order).astype(complex)
    direct = np.ones((s.size, 1))
    for _ in range(iterations):
        poles = _sort_conjugate(relocate_poles(s, f, poles, direct, weight, weight))
    x = solve_residues(s, f, poles, direct, weight, weight).solution
    A, b = pole_realisation(poles)
    c, d = x[:order], float(x[order])
    if abs(d) < 1e-300:
        raise np.linalg.LinAlgError("zero direct term")
    zeros = np.linalg.eigvals(A - np.outer(b, c) / d)
    return poles, zeros, d


def _section(num_roots: np.ndarray, den_roots: np.ndarray) -> control.StateSpace:
    """Biproper section ∏(s − z)/∏(s − p) of degree 1 or 2 (monic, → 1 at s = ∞)."""
    num = np.real(np.poly(num_roots))
    den = np.real(np.poly(den_roots))
    if den.size == 2:
        return control.StateSpace([[-den[1]]], [[1.0]], [[num[1] - den[1]]], [[1.0]])
    a1, a0 = den[1], den[2]
    b1, b0 = num[1], num[2]
    A = np.array([[0.0, 1.0], [-a0, -a1]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[b0 - a0, b1 - a1]])
    return control.StateSpace(A, B, C, [[1.0]])


def _groups(roots: np.ndarray) -> list[np.ndarray]:
    """Split a conjugate-closed root set into conjugate pairs, then real pairs, then a single real."""
    roots = _sort_conjugate(roots)
    cplx = [roots[i:i + 2] for i in range(roots.size) if roots[i].imag > 0]
    reals = sorted(r.real for r in roots if r.imag == 0)
    pairs = [np.array(reals[i:i + 2], dtype=complex) for i in range(0, len(reals) - 1, 2)]
    single = [np.array([reals[-1]], dtype=complex)] if len(reals) % 2 else []
    return cplx + pairs + single


def _cascade(gain: float, zeros: np.ndarray, poles: np.ndarray) -> control.StateSpace:
    """State-space cascade of biproper sections times ``gain``."""
    zg, pg = _groups(zeros), _groups(poles)
    # Pair sections of equal degree; both lists have the same number of degree-1 groups.
    z2 = [g for g in zg if g.size == 2]
    p2 = [g for g in pg if g.size == 2]
    z1 = [g for g in zg if g.size == 1]
    p1 = [g for g in pg if g.size == 1]
    sys = control.StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[gain]])
    for zn, pd in list(zip(z2, p2)) + list(zip(z1, p1)):
        sys = control.series(sys, _section(zn, pd))
    return sys


def _log_error(omega: np.ndarray, d: np.ndarray, weight: np.ndarray, gain: float,
               zeros: np.ndarray, poles: np.ndarray) -> float:
    s = 1j * omega[:, None]
    logmag = np.log(gain) + np.sum(np.log(np.abs(s - zeros[None])), axis=1) \
        - np.sum(np.log(np.abs(s - poles[None])), axis=1)
    return float(np.max(weight * np.abs(logmag - np.log(d))))


def _make_fit(gain: float, zeros: np.ndarray, poles: np.ndarray, error: float) -> DScaleFit:
    return DScaleFit(order=int(poles.size), error=error, gain=gain, zeros=zeros, poles=poles)


def _validate(omega: np.ndarray, d: np.ndarray, weight: np.ndarray) -> None:
    if omega.ndim != 1 or omega.size < 2:
        raise InputError("omega", "must be a 1-D array of at least 2 frequencies")
    if not np.all(np.isfinite(omega)) or np.any(omega <= 0) or np.any(np.diff(omega) <= 0):
        raise InputError("omega", "must be finite, positive and strictly increasing (rad/s)")
    if d.shape != omega.shape or not np.all(np.isfinite(d)) or np.any(d <= 0):
        raise InputError("d", "must be finite and > 0, one value per frequency")
    if weight.shape != omega.shape or not np.all(np.isfinite(weight)) or np.any(weight < 0) or weight.max() <= 0:
        raise InputError("weight", "must be finite, >= 0, not all zero, one value per frequency")


def fit_dscale(omega: np.ndarray, d: np.ndarray, *, weight: np.ndarray | None = None,
               max_order: int = 6, tol: float = 0.05, iterations: int = 20,
               order: int | None = None, phase: np.ndarray | None = None) -> DScaleFit:
    """Fit a stable, minimum-phase, biproper ``D(s)`` with ``|D(jω)| ≈ d(ω)``.

    Parameters
    ----------
    omega : array_like, shape (k,)
        Strictly increasing positive frequencies, rad/s.
    d : array_like, shape (k,)
        Positive D-scale magnitudes.
    weight : array_like, shape (k,), optional
        Non-negative weights of the log-magnitude error (normalised to max 1); e.g.
        the μ curve, so that the fit is tight where μ is near its peak. Default: 1.
    max_order : int
        Largest order tried, in [0, 20].
    tol : float
        Accepted weighted peak error of ``ln|D|`` (> 0).
    iterations : int
        Vector-fitting pole-relocation iterations per order.
    order : int, optional
        Fit exactly this order instead of selecting one (``max_order`` and ``tol``
        are then ignored).
    phase : array_like, shape (k,), optional
        ``minimum_phase_phase(omega, d)`` if already computed (it depends on the
        data only, so callers fitting several orders can compute it once).

    Returns
    -------
    DScaleFit
        The lowest-order fit within ``tol``, or the best fit up to ``max_order``;
        with ``order`` given, the fit of that order.
    """
    omega = np.asarray(omega, dtype=float)
    d = np.asarray(d, dtype=float)
    weight = np.ones_like(omega) if weight is None else np.asarray(weight, dtype=float)
    _validate(omega, d, weight)
    if order is not None:
        if not 0 <= order <= 20:
            raise InputError("order", f"must be in [0, 20], got {order}")
        return _fit_fixed_order(omega, d, weight / weight.max(), order, iterations, phase)
    if not 0 <= max_order <= 20:
        raise InputError("max_order", f"must be in [0, 20], got {max_order}")
    if not tol > 0:
        raise InputError("tol", f"must be > 0, got {tol}")
    weight = weight / weight.max()
    best = _fit_fixed_order(omega, d, weight, 0, iterations, phase)
    if phase is None and max_order > 0 and best.error > tol:
        phase = minimum_phase_phase(omega, d)
    for n in range(1, max_order + 1):
        if best.error <= tol:
            break
        candidate = _fit_fixed_order(omega, d, weight, n, iterations, phase)
        if candidate.error < best.error:
            best = candidate
    return best


def _fit_fixed_order(omega: np.ndarray, d: np.ndarray, weight: np.ndarray, order: int,
                     iterations: int, phase: np.ndarray | None) -> DScaleFit:
    """Fit of exactly ``order``; falls back to the constant fit if vector fitting breaks down."""
    # Order 0: the weighted least-squares constant in log magnitude.
    w2 = weight ** 2
    gain0 = float(np.exp(np.sum(w2 * np.log(d)) / np.sum(w2)))
    empty = np.zeros(0, dtype=complex)
    constant = _make_fit(gain0, empty, empty, _log_error(omega, d, weight, gain0, empty, empty))
    if order == 0:
        return constant
    if phase is None:
        phase = minimum_phase_phase(omega, d)
    f = d * np.exp(1j * np.asarray(phase, dtype=float))
    fit_weight = np.maximum(weight, 1e-3) / d  # relative error, never fully ignoring a point
    try:
        poles, zeros, direct = _vector_fit(1j * omega, f, fit_weight, order, iterations)
    except np.linalg.LinAlgError:
        return constant
    zeros = _sort_conjugate(reflect_into_left_half_plane(zeros))
    gain = abs(direct)
    zeros, poles = _cancel_near_pairs(zeros, poles)
    return _make_fit(gain, zeros, poles, _log_error(omega, d, weight, gain, zeros, poles))


def _cancel_near_pairs(zeros: np.ndarray, poles: np.ndarray, rel: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Drop pole–zero pairs closer than ``rel`` × their modulus (conjugates together).

    Such pairs change ``|D|`` by at most about ``rel`` but make the D-scaled plant
    nearly uncontrollable and unobservable, which the H∞ Riccati solvers do not
    tolerate.
    """
    zeros, poles = list(_sort_conjugate(zeros)), list(_sort_conjugate(poles))
    changed = True
    while changed:
        changed = False
        for i, z in enumerate(zeros):
            if z.imag < 0:
                continue
            for j, p in enumerate(poles):
                same_kind = (z.imag > 0) == (p.imag > 0)
                if same_kind and p.imag >= 0 and abs(z - p) < rel * abs(p):
                    k = 2 if z.imag > 0 else 1
                    del zeros[i:i + k]
                    del poles[j:j + k]
                    changed = True
                    break
            if changed:
                break
    return np.array(zeros, dtype=complex), np.array(poles, dtype=complex)
