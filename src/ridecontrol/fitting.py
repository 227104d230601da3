"""Vector fitting (Gustavsen & Semlyen 1999): the real basis, the pole relocation and the residue solve.

One implementation for the two rational fits of the package: the radiation
memory of :mod:`ridecontrol.vessel.radiation` and the D scales of
:mod:`ridecontrol.robust.dfit`. A response ``f(s)`` is written on a set of poles
closed under conjugation as

    f(s) ≈ Σ_i x_i φ_i(s) + Σ_k y_k g_k(s),

with the real partial-fraction basis ``φ`` (one column ``1/(s − p)`` per real
pole, two columns ``1/(s − p) + 1/(s − p̄)`` and ``j/(s − p) − j/(s − p̄)`` per
conjugate pair, so that real coefficients give a real system) and fixed columns
``g`` chosen by the caller (a direct term, ``s``, ``1/s``). One relocation step
fits ``σ(s) f(s) ≈ Σ x φ + Σ y g`` with ``σ(s) = 1 + Σ c̃ φ`` and moves the
poles to the zeros of σ, reflected into the left half plane. Every least-squares
problem is solved on real rows (real and imaginary parts, each with its own
weight) with unit-norm columns, which keeps the basis of poles spread over
decades well conditioned.

Poles may be given either with both members of each pair or with the upper
(positive imaginary part) member only: lower members are skipped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LinearSolve", "MIN_REFLECTED_DAMPING", "partial_fraction_basis", "pole_realisation",
           "reflect_into_left_half_plane", "relocate_poles", "solve_residues", "weighted_rows"]

MIN_REFLECTED_DAMPING: float = 1e-6
"""Smallest −Re r/|r| a reflected root keeps, so that a root on the imaginary axis moves strictly into the left."""


def partial_fraction_basis(s: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """Real partial-fraction basis: one column per real pole, two per conjugate pair.

    Parameters
    ----------
    s : ndarray, complex, shape (k,)
        Laplace variable at the data (``jω``).
    poles : ndarray, complex
        Poles; a pair is represented by its upper member (a lower member is skipped).

    Returns
    -------
    ndarray, complex, shape (k, n)
        ``1/(s − p)`` for a real ``p``; ``1/(s − p) + 1/(s − p̄)`` and ``j/(s − p) − j/(s − p̄)`` for a pair.
    """
    cols = []
    for p in poles:
        if abs(p.imag) == 0.0:
            cols.append(1.0 / (s - p.real))
        elif p.imag > 0:
            cols.append(1.0 / (s - p) + 1.0 / (s - np.conj(p)))
            cols.append(1j / (s - p) - 1j / (s - np.conj(p)))
    return np.stack(cols, axis=1)


def pole_realisation(poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real block-diagonal ``(A, b)`` with ``c (sI − A)⁻¹ b = Σ c_i φ_i(s)`` for the basis of :func:`partial_fraction_basis`.

    Parameters
    ----------
    poles : ndarray, complex
        As for :func:`partial_fraction_basis`.

    Returns
    -------
    a : ndarray, shape (n, n)
        A ``[[p]]`` block per real pole, ``[[σ, ω], [−ω, σ]]`` per pair σ ± jω.
    b : ndarray, shape (n,)
        1 per real pole, ``[2, 0]`` per pair.
    """
    blocks, bs = [], []
    for p in poles:
        if abs(p.imag) == 0.0:
            blocks.append(np.array([[p.real]]))
            bs.append([1.0])
        elif p.imag > 0:
            blocks.append(np.array([[p.real, p.imag], [-p.imag, p.real]]))
            bs.append([2.0, 0.0])
    n = sum(blk.shape[0] for blk in blocks)
    a = np.zeros((n, n))
    i = 0
    for blk in blocks:
        m = blk.shape[0]
        a[i:i + m, i:i + m] = blk
        i += m
    return a, np.concatenate(bs)


def weighted_rows(matrix: np.ndarray, weight_re: np.ndarray, weight_im: np.ndarray) -> np.ndarray:
    """Real rows of a complex least-squares matrix: real parts times ``weight_re`` over imaginary parts times ``weight_im``.

    Parameters
    ----------
    matrix : ndarray, complex, shape (k, m)
        One row per data point.
    weight_re, weight_im : ndarray, shape (k,)
        Weights of the real and of the imaginary part of each point's residual.

    Returns
    -------
    ndarray, shape (2k, m)
        The stacked real rows.
    """
    return np.concatenate([matrix.real * weight_re[:, None], matrix.imag * weight_im[:, None]], axis=0)


@dataclass(frozen=True)
class LinearSolve:
    """A weighted linear least-squares problem on real rows, solved with unit-norm columns.

    Parameters
    ----------
    rows : ndarray, shape (2k, m)
        Weighted real rows divided by their column norms.
    rhs : ndarray, shape (2k,)
        Weighted real right-hand side.
    scale : ndarray, shape (m,)
        Column norms (1 for a zero column): unknown = scaled unknown / scale.
    scaled_solution : ndarray, shape (m,)
        Least-squares solution of ``rows x = rhs``.
    """

    rows: np.ndarray
    rhs: np.ndarray
    scale: np.ndarray
    scaled_solution: np.ndarray

    @property
    def solution(self) -> np.ndarray:
        """The coefficients of the unscaled columns."""
        return self.scaled_solution / self.scale


def _solve(matrix: np.ndarray, f: np.ndarray, weight_re: np.ndarray, weight_im: np.ndarray) -> LinearSolve:
    """Weighted least squares of ``matrix x ≈ f`` on real rows with unit-norm columns."""
    rows = weighted_rows(matrix, weight_re, weight_im)
    rhs = np.concatenate([f.real * weight_re, f.imag * weight_im])
    scale = np.linalg.norm(rows, axis=0)
    scale[scale == 0] = 1.0
    x = np.linalg.lstsq(rows / scale, rhs, rcond=None)[0]
    return LinearSolve(rows=rows / scale, rhs=rhs, scale=scale, scaled_solution=x)


def reflect_into_left_half_plane(roots: np.ndarray, min_damping: float = MIN_REFLECTED_DAMPING) -> np.ndarray:
    """Roots mirrored in the imaginary axis where unstable (``r → −r̄``), which leaves ``|jω − r|`` unchanged.

    Parameters
    ----------
    roots : ndarray, complex
        Poles or zeros.
    min_damping : float
        Smallest ``−Re r / |r|`` kept, so that a root on the axis moves strictly into the left half plane.

    Returns
    -------
    ndarray, complex
        Roots with ``Re r ≤ −min_damping |r|``.
    """
    roots = np.asarray(roots, dtype=complex)
    real = np.minimum(-np.abs(roots.real), -min_damping * np.abs(roots))
    return real + 1j * roots.imag


def relocate_poles(s: np.ndarray, f: np.ndarray, poles: np.ndarray, fixed_columns: np.ndarray,
                   weight_re: np.ndarray, weight_im: np.ndarray) -> np.ndarray:
    """One vector-fitting step: the zeros of σ(s), reflected into the left half plane, as the new poles.

    Parameters
    ----------
    s : ndarray, complex, shape (k,)
        Laplace variable at the data (``jω``).
    f : ndarray, complex, shape (k,)
        Response to fit.
    poles : ndarray, complex
        Current poles (see :func:`partial_fraction_basis`).
    fixed_columns : ndarray, complex, shape (k, m)
        Columns fitted besides the basis (direct term, ``s``, ``1/s``); m may be 0.
    weight_re, weight_im : ndarray, shape (k,)
        Weights of the real and imaginary parts of the residual.

    Returns
    -------
    ndarray, complex
        The new poles, both members of each pair, unordered.
    """
    phi = partial_fraction_basis(s, poles)
    solve = _solve(np.concatenate([phi, fixed_columns, -f[:, None] * phi], axis=1), f, weight_re, weight_im)
    sigma_coeffs = solve.solution[phi.shape[1] + fixed_columns.shape[1]:]
    a, b = pole_realisation(poles)
    # σ(s) = 1 + c̃ (sI − A)⁻¹ b: its zeros are the eigenvalues of A − b c̃.
    return reflect_into_left_half_plane(np.linalg.eigvals(a - np.outer(b, sigma_coeffs)))


def solve_residues(s: np.ndarray, f: np.ndarray, poles: np.ndarray, fixed_columns: np.ndarray,
                   weight_re: np.ndarray, weight_im: np.ndarray) -> LinearSolve:
    """Residues (basis coefficients) and fixed-column coefficients for fixed poles.

    Parameters
    ----------
    s, f, poles, fixed_columns, weight_re, weight_im
        As for :func:`relocate_poles`.

    Returns
    -------
    LinearSolve
        Its ``solution`` holds the basis coefficients (real, then real and imaginary part of each pair's
        upper residue) followed by the fixed columns' coefficients.
    """
    phi = partial_fraction_basis(s, poles)
    return _solve(np.concatenate([phi, fixed_columns], axis=1), f, weight_re, weight_im)
