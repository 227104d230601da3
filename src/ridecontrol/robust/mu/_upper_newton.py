"""Exact Hessian of the soft-max upper-bound objective for scalar-D structures.

For structures whose D scalings are scalars (full complex blocks and 1×1 scalar
blocks, which covers the WPC structure and every structure AB13MD accepts), the
objective of :mod:`._upper`,

    f(x) = (1/t) log tr exp(t H(x)),   H = M̃^H M̃ + j(Ĝ^H M̃ − M̃^H Ĝ),
    M̃ = diag(e^{x_l}) M diag(e^{−x_r}),  Ĝ = Σ_r s g_r E_r,

has a closed-form Hessian (second derivative of a spectral function, e.g.
Lewis & Sendov 2001): in the eigenbasis ``H = V Λ V^H`` with soft-max weights
``p_i`` and ``Ẽ_k = V^H ∂_k H V``,

    ∂²f/∂x_k∂x_l = Σ_ij Γ_ij Re(Ẽ_k,ij conj(Ẽ_l,ij)) − t g_k g_l + tr(P ∂²_kl H),
    Γ_ij = (p_i − p_j)/(λ_i − λ_j)  (→ t p_i as λ_j → λ_i),   P = V diag(p) V^H.

A damped Newton method on it converges in a few steps per sharpness stage where
BFGS needs hundreds (the smoothed λ_max is badly conditioned at high sharpness).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ._scaling import (ScalarIndex, finite_or_identity, reject_non_finite, safe_eigh,
                       softmax_of_eigenvalues)

Recorder = Callable[[np.ndarray, np.ndarray, np.ndarray], None]

#: Newton iterations of the trust-region shift's secular equation
_SHIFT_ITERATIONS = 6
#: trials per Newton iteration (each rejected one shrinks the radius by 4 or more)
_MAX_TRIALS = 30
#: largest trust radius: a log-scale never moves by more than 5 (e^5) in one step
_MAX_RADIUS = 5.0
#: a matrix whose radius shrinks below this has converged
_MIN_RADIUS = 1e-12
#: eigenvalues of H with a soft-max weight below this take no part in the Hessian: every
#: term they would add is at most this weight times the sharpness times ‖∂H‖² (relative
#: 1e-14 of the kept ones), and dropping them shrinks the (F, p, m, m) derivative arrays
_ACTIVE_WEIGHT = 1e-14


def _scaled_matrices(M: np.ndarray, x: np.ndarray, si: ScalarIndex, g_scale: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """``M̃ = diag(e^{x_l}) M diag(e^{−x_r})`` and the real-block ``ĝ = s·sinh(y)``.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x : ndarray (F, p)
        ``nb − 1`` log-d values then one y per real block.
    si : ScalarIndex
        Index vectors of the structure.
    g_scale : ndarray (F,)
        Units s of the g parameters.

    Returns
    -------
    Mt, g
        Scaled matrices (F, n, m) (non-finite where a trial step overflowed) and
        ĝ (F, n_real).
    """
    F = x.shape[0]
    nd = si.n_blocks - 1
    logd = np.zeros((F, si.n_blocks))
    logd[:, :nd] = x[:, :nd]
    with np.errstate(over="ignore", invalid="ignore"):
        d = np.exp(logd)
        Mt = M * (d[:, si.left_block][:, :, None] / d[:, si.right_block][:, None, :])
    # g = s·sinh(y): the optimal G of a weakly coupled real block can be huge, and
    # sinh reaches it in a few steps while keeping unit curvature near 0
    g = np.sinh(x[:, nd:]) * g_scale[:, None]
    return Mt, g


def _scalar_hermitian(Mt: np.ndarray, g: np.ndarray, si: ScalarIndex) -> np.ndarray:
    """``H = M̃^H M̃ + j(Ĝ^H M̃ − M̃^H Ĝ)`` with Ĝ non-zero only at the real 1×1 blocks.

    Parameters
    ----------
    Mt : ndarray (F, n, m)
        Scaled matrices.
    g : ndarray (F, n_real)
        ĝ of each real block.
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    ndarray (F, m, m)
        Hermitian H.
    """
    H = np.conj(np.swapaxes(Mt, 1, 2)) @ Mt
    if g.shape[1]:
        X = np.zeros_like(H)
        X[:, si.g_cols, :] = g[:, :, None] * Mt[:, si.g_rows, :]
        H = H + 1j * (X - np.conj(np.swapaxes(X, 1, 2)))
    return H


@dataclass(frozen=True)
class _NewtonPoint:
    """H's eigen-decomposition at one parameter point and the first derivatives of H.

    Parameters
    ----------
    Mt : ndarray (F, n, m)
        Scaled matrices ``M̃``.
    V : ndarray (F, m, m)
        Eigenvectors of H.
    lam : ndarray (F, m)
        Eigenvalues of H, ascending.
    pw : ndarray (F, m)
        Soft-max weights of the eigenvalues.
    sharpness : ndarray (F,)
        Absolute soft-max sharpness t.
    g_scale : ndarray (F,)
        Units s of the g parameters.
    E : ndarray (F, p, r, m)
        Rows ``i`` of the r active (largest) eigenvalues of ``Ẽ_k = V^H ∂_k H V``, over
        log-d then g parameters.
    Z : ndarray (F, n, m)
        ``z_i = (M̃ − jĜ) v_i`` as columns.
    U : ndarray (F, n, m)
        ``u_i = M̃ v_i`` as columns.
    """

    Mt: np.ndarray
    V: np.ndarray
    lam: np.ndarray
    pw: np.ndarray
    sharpness: np.ndarray
    g_scale: np.ndarray
    E: np.ndarray
    Z: np.ndarray
    U: np.ndarray


def _eigen_derivatives(Mt: np.ndarray, V: np.ndarray, g: np.ndarray, si: ScalarIndex,
                       g_scale: np.ndarray, r: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows ``i`` of the r largest eigenvalues of ``Ẽ_k = V^H ∂_k H V`` (log-d first, then g).

    With ``∂_b M̃ = P_b M̃ − M̃ Q_b`` (``P_b``, ``Q_b`` the 0/1 diagonals of block b's
    rows and columns), ``∂_b H = W^H ∂_b M̃ + h.c.`` for ``W = M̃ − jĜ``, so
    ``V^H ∂_b H V = Σ_{a∈b} z̄_a u_aᵀ − Σ_{k∈b} ȳ_k v_kᵀ + h.c.`` with ``z_a``, ``u_a``,
    ``v_k`` and ``y_k`` the rows of ``Z = W V``, ``U = M̃ V``, ``V`` and ``Y = M̃^H Z``:
    a block sum of outer products. Only the rows ``i`` of the r active eigenvalues are
    formed (``Ẽ_k`` is Hermitian, so they give the columns too).

    Parameters
    ----------
    Mt : ndarray (F, n, m)
        Scaled matrices.
    V : ndarray (F, m, m)
        Eigenvectors of H.
    g : ndarray (F, n_real)
        ĝ of each real block.
    si : ScalarIndex
        Index vectors of the structure.
    g_scale : ndarray (F,)
        Units of the g parameters.
    r : int
        Number of active (largest) eigenvalues, the last r columns of V.

    Returns
    -------
    E, Z, U
        As the fields of :class:`_NewtonPoint`.
    """
    nd = si.n_blocks - 1
    F, n, m = Mt.shape
    U = Mt @ V                                   # u_i = M̃ v_i (columns)
    Z = U.copy()
    Vq = V[:, si.g_cols, :]                      # (F, nr, m): v_i[q_r]
    if g.shape[1]:
        Z[:, si.g_rows, :] -= 1j * g[:, :, None] * Vq   # z = (M̃ − jĜ) v
    Y = np.conj(np.swapaxes(Mt, 1, 2)) @ Z
    E = np.empty((F, nd + g.shape[1], r, m), dtype=complex)
    if nd:
        # Ẽ_b,ij = Ed_ij + conj(Ed_ji) for i active: both orders of each outer product
        rows = (np.conj(Z[:, :, -r:])[:, :, :, None] * U[:, :, None, :]
                + np.conj(U[:, :, -r:])[:, :, :, None] * Z[:, :, None, :]).reshape(F, n, r * m)
        cols = (np.conj(Y[:, :, -r:])[:, :, :, None] * V[:, :, None, :]
                + np.conj(V[:, :, -r:])[:, :, :, None] * Y[:, :, None, :]).reshape(F, m, r * m)
        E[:, :nd] = (si.left_onehot[:, :nd].T @ rows
                     - si.right_onehot[:, :nd].T @ cols).reshape(F, nd, r, m)
    if g.shape[1]:
        Up = U[:, si.g_rows, :]                  # (F, nr, m): u_i[p_r]
        # (V^H ∂_g H V)_ij = s j (conj(v_i[q]) u_j[p] − conj(u_i[p]) v_j[q])
        Eg = (np.conj(Vq[:, :, -r:])[:, :, :, None] * Up[:, :, None, :]
              - np.conj(Up[:, :, -r:])[:, :, :, None] * Vq[:, :, None, :])
        E[:, nd:] = 1j * Eg * g_scale[:, None, None, None]
    return E, Z, U


def _spectral_hessian(pt: _NewtonPoint, grad: np.ndarray) -> np.ndarray:
    """``Σ_ij Γ_ij Re(Ẽ_k,ij conj(Ẽ_l,ij)) − t g_k g_l``: the part at fixed ∂²H = 0.

    The sum is symmetric in (i, j) and Γ vanishes where neither eigenvalue is active,
    so it runs over active i and all j, twice where j is not active.

    Parameters
    ----------
    pt : _NewtonPoint
        The evaluation point.
    grad : ndarray (F, p)
        Gradient (before the sinh chain rule).

    Returns
    -------
    ndarray (F, p, p)
        The spectral-function part of the Hessian.
    """
    F, p, r, m = pt.E.shape
    t = pt.sharpness[:, None]
    la, pa = pt.lam[:, -r:], pt.pw[:, -r:]
    dl = la[:, :, None] - pt.lam[:, None, :]
    dp = pa[:, :, None] - pt.pw[:, None, :]
    small = np.abs(t[:, :, None] * dl) < 1e-6
    with np.errstate(divide="ignore", invalid="ignore"):
        Gam = np.where(small, t[:, :, None] * 0.5 * (pa[:, :, None] + pt.pw[:, None, :]),
                       dp / np.where(small, 1.0, dl))
    Gam[:, :, :m - r] *= 2.0
    # Re(Σ Γ E_k conj(E_l)) with real Γ: one real product of the stacked real and imaginary parts
    Ef = pt.E.reshape(F, p, r * m)
    Er = np.concatenate([Ef.real, Ef.imag], axis=2)
    hess = (Er * np.tile(Gam.reshape(F, 1, -1), 2)) @ np.swapaxes(Er, 1, 2)
    hess -= pt.sharpness[:, None, None] * grad[:, :, None] * grad[:, None, :]
    return hess


def _weighted_gram(A: np.ndarray, B: np.ndarray, pw: np.ndarray) -> np.ndarray:
    """``Σ_i p_i conj(A[:, i]) B[:, i]ᵀ``: the soft-max weighted Gram matrix of two row sets.

    Parameters
    ----------
    A : ndarray (F, r, m)
        First rows (columns indexed by the eigenvalue i).
    B : ndarray (F, s, m)
        Second rows.
    pw : ndarray (F, m)
        Soft-max weights p_i.

    Returns
    -------
    ndarray (F, r, s)
        ``out[a, k] = Σ_i p_i conj(A_ai) B_ki``.
    """
    return (np.conj(A) * pw[:, None, :]) @ np.swapaxes(B, 1, 2)


def _log_d_curvature(pt: _NewtonPoint, si: ScalarIndex) -> np.ndarray:
    """``tr(P ∂²H)`` over log-d × log-d.

    ``∂²_bc H = (W^H (∂²_bc M̃) + ∂_b M̃^H ∂_c M̃) + h.c.`` with
    ``∂²_bc M̃ = C_b ∘ C_c ∘ M̃``, ``C_b[a, k] = [a ∈ b] − [k ∈ b]``; the first part is a
    block sum of ``M̃ ∘ Ω`` (``Ω = Σ p_i z̄_i v_iᵀ``), the second the p-weighted inner products of
    ``∂_b M̃ v_i = P_b u_i − M̃ Q_b v_i``, expanded into block sums of ``Σ p_i |u_ai|²``,
    ``M̃ ∘ S`` (``S = Σ p_i ū_i v_iᵀ``) and ``M̃^H M̃ ∘ R`` (``R = Σ p_i v̄_i v_iᵀ``).

    Parameters
    ----------
    pt : _NewtonPoint
        The evaluation point.
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    ndarray (F, nd, nd)
        The second-derivative term of the log-d block.
    """
    nd = si.n_blocks - 1
    r = pt.E.shape[2]                                          # sums over active i only
    Z, U, V, pa = pt.Z[:, :, -r:], pt.U[:, :, -r:], pt.V[:, :, -r:], pt.pw[:, -r:]
    Lo, Ro = si.left_onehot[:, :nd], si.right_onehot[:, :nd]
    # Σ_ak C_b C_c (M̃ ∘ Ω)_ak with C_b[a, k] = [a ∈ b] − [k ∈ b], expanded into block sums
    K = pt.Mt * _weighted_gram(Z, V, pa)                       # M̃ ∘ Ω
    X = Lo.T @ K @ Ro
    dd = -2.0 * (X.real + np.swapaxes(X.real, 1, 2))
    R = _weighted_gram(V, V, pa)
    T2 = Lo.T @ (pt.Mt * _weighted_gram(U, V, pa)) @ Ro
    T4 = Ro.T @ ((np.conj(np.swapaxes(pt.Mt, 1, 2)) @ pt.Mt) * R) @ Ro
    T1 = (np.abs(U) ** 2 @ pa[:, :, None])[:, :, 0] @ Lo
    gram = T4.real - T2.real - np.swapaxes(T2.real, 1, 2)
    idx = np.arange(nd)
    gram[:, idx, idx] += T1 + (K.sum(axis=2) @ Lo + K.sum(axis=1) @ Ro).real
    return dd + 2.0 * gram


def _log_d_g_curvature(pt: _NewtonPoint, si: ScalarIndex) -> np.ndarray:
    """``tr(P ∂²H)`` over log-d × g: ``−2 s Σ_i p_i Im(conj(v_i[q_r]) ∂_b u_i[p_r])``.

    ``∂_b u_i[p_r] = [p_r ∈ b] u_i[p_r] − Σ_{k∈b} M̃[p_r, k] v_i[k]``.

    Parameters
    ----------
    pt : _NewtonPoint
        The evaluation point.
    si : ScalarIndex
        Index vectors of the structure (where the real blocks sit).

    Returns
    -------
    ndarray (F, nd, n_real)
        The mixed second-derivative term.
    """
    nd = si.n_blocks - 1
    r = pt.E.shape[2]                                          # sums over active i only
    V, pa = pt.V[:, :, -r:], pt.pw[:, -r:]
    Vq = V[:, si.g_cols, :]
    own = np.sum(np.conj(Vq) * pt.U[:, si.g_rows, -r:] * pa[:, None, :], axis=2)   # (F, nr)
    cross = (pt.Mt[:, si.g_rows, :] * _weighted_gram(Vq, V, pa)) @ si.right_onehot[:, :nd]
    X = si.left_onehot[si.g_rows, :nd][None] * own[:, :, None] - cross              # (F, nr, nd)
    return -2.0 * np.swapaxes(X.imag, 1, 2) * pt.g_scale[:, None, None]


def _hessian(pt: _NewtonPoint, grad: np.ndarray, si: ScalarIndex) -> np.ndarray:
    """Exact Hessian of the soft-max in the (log-d, g) parameters (module formula).

    Parameters
    ----------
    pt : _NewtonPoint
        The evaluation point.
    grad : ndarray (F, p)
        Gradient in (log-d, g).
    si : ScalarIndex
        The structure's index vectors.

    Returns
    -------
    ndarray (F, p, p)
        Symmetric Hessian.
    """
    nd = si.n_blocks - 1
    nr = grad.shape[1] - nd
    hess = _spectral_hessian(pt, grad)
    if nd:
        hess[:, :nd, :nd] += _log_d_curvature(pt, si)
    if nr and nd:
        dg = _log_d_g_curvature(pt, si)
        hess[:, :nd, nd:] += dg
        hess[:, nd:, :nd] += np.swapaxes(dg, 1, 2)
    return 0.5 * (hess + np.swapaxes(hess, 1, 2))


def _sinh_chain_rule(y: np.ndarray, grad: np.ndarray, hess: np.ndarray | None, nd: int
                     ) -> tuple[np.ndarray, np.ndarray | None]:
    """Gradient and Hessian in ``y`` from those in ``g = s sinh(y)`` (log-d unchanged).

    Parameters
    ----------
    y : ndarray (F, p)
        Parameters (log-d then y).
    grad : ndarray (F, p)
        Gradient in (log-d, g/s).
    hess : ndarray (F, p, p) or None
        Hessian in (log-d, g/s).
    nd : int
        Number of log-d parameters.

    Returns
    -------
    grad, hess
        In (log-d, y).
    """
    ch = np.cosh(y[:, nd:])
    if hess is not None:
        J = np.concatenate([np.ones((y.shape[0], nd)), ch], axis=1)
        hess = hess * J[:, :, None] * J[:, None, :]
        idx = np.arange(nd, y.shape[1])
        hess[:, idx, idx] += grad[:, nd:] * np.tanh(y[:, nd:]) * ch
    grad = grad.copy()
    grad[:, nd:] *= ch
    return grad, hess


def softmax_newton_terms(M: np.ndarray, x: np.ndarray, si: ScalarIndex, sharpness: np.ndarray,
                         g_scale: np.ndarray, hessian: bool = True
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
    """Soft-max value, gradient, exact λ_max and (optionally) Hessian, batched on axis 0.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x : ndarray (F, p)
        ``nb − 1`` log-d values then one y per real block, ``ĝ = g_scale · sinh(y)``.
    si : ScalarIndex
        Index vectors of the structure.
    sharpness : ndarray (F,)
        Absolute soft-max sharpness t.
    g_scale : ndarray (F,)
        Units of the g parameters.
    hessian : bool
        Also return the Hessian.

    Returns
    -------
    f, grad, lam_max, hess
        Shapes (F,), (F, p), (F,), (F, p, p) or None. Non-finite trial points give
        ``f = lam_max = inf``.
    """
    nd = si.n_blocks - 1
    Mt, g = _scaled_matrices(M, x, si, g_scale)
    lam, V, bad = safe_eigh(_scalar_hermitian(Mt, g, si))
    f, pw, lam_max = softmax_of_eigenvalues(lam, sharpness)
    r = max(int(np.max(np.sum(pw >= _ACTIVE_WEIGHT, axis=1), initial=1)), 1)
    m = lam.shape[1]
    pt = _NewtonPoint(Mt, V, lam, pw, sharpness, g_scale,
                      *_eigen_derivatives(Mt, V, g, si, g_scale, r))
    diag = np.arange(r)
    grad = np.einsum("fki,fi->fk", pt.E[:, :, diag, m - r + diag], pw[:, -r:]).real
    hess = _hessian(pt, grad, si) if hessian else None
    if g.shape[1]:
        grad, hess = _sinh_chain_rule(x, grad, hess, nd)
    f, grad, lam_max = reject_non_finite(bad, f, grad, lam_max)
    if hess is not None and bad.any():
        hess = np.where(bad[:, None, None], np.eye(x.shape[1]), hess)
    return f, grad, lam_max, hess


@dataclass(frozen=True)
class NewtonObjective:
    """The soft-max objective of one stage, as :func:`newton_stage` evaluates it.

    Parameters
    ----------
    value : callable
        ``value(rows, x) -> (f, lam_max)``: soft-max and exact ``λ_max`` only (one
        ``eigvalsh``), for line-search trials.
    terms : callable
        ``terms(rows, x) -> (f, grad, lam_max, hess)``, for accepted points.
    """

    value: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
    terms: Callable[[np.ndarray, np.ndarray],
                    tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]


def softmax_value(M: np.ndarray, x: np.ndarray, si: ScalarIndex, sharpness: np.ndarray,
                  g_scale: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Soft-max value and exact ``λ_max`` at ``x`` without derivatives (line-search trials).

    Parameters
    ----------
    M : ndarray (F, n, m)
        The stack of matrices.
    x : ndarray (F, p)
        Trial parameters, laid out as for :func:`softmax_newton_terms`.
    si : ScalarIndex
        The structure's index vectors.
    sharpness : ndarray (F,)
        The stage's absolute sharpness.
    g_scale : ndarray (F,)
        The s of ``ĝ = s·sinh(y)``.

    Returns
    -------
    f, lam_max
        Shapes (F,), (F,); ``∞`` where a trial point overflowed.
    """
    Mt, g = _scaled_matrices(M, x, si, g_scale)
    H, bad = finite_or_identity(_scalar_hermitian(Mt, g, si))
    f, _, lam_max = softmax_of_eigenvalues(np.linalg.eigvalsh(H), sharpness)
    return np.where(bad, np.inf, f), np.where(bad, np.inf, lam_max)


def _trust_region_shift(ev: np.ndarray, gq: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Shift μ ≥ 0 with ``‖(|Λ| + μ)^{-1} Q^T g‖ ≈ radius`` (0 when the step fits).

    Newton's method on ``1/‖d(μ)‖ − 1/radius`` (nearly linear in μ, Moré & Sorensen
    1983), started from ``‖g‖/radius``, where the step surely fits, and kept there.

    Parameters
    ----------
    ev : ndarray (F, p)
        Absolute Hessian eigenvalues.
    gq : ndarray (F, p)
        Gradients in the eigenbasis.
    radius : ndarray (F,)
        Trust radii.

    Returns
    -------
    ndarray (F,)
        The shifts.
    """
    g2 = gq ** 2
    out = np.zeros(radius.shape)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # only the rows whose Newton step leaves the region iterate
        rows = np.flatnonzero(~(np.sqrt(np.sum(g2 / ev ** 2, axis=1)) <= radius))
        if rows.size == 0:
            return out
        g2, ev, inv_r = g2[rows], ev[rows], 1.0 / radius[rows]
        hi = np.sqrt(g2.sum(axis=1)) * inv_r
        mu = hi.copy()
        for _ in range(_SHIFT_ITERATIONS):
            q = g2 / (ev + mu[:, None]) ** 2               # g_i² / (λ_i + μ)²
            norm2 = q.sum(axis=1)
            inv_norm = 1.0 / np.sqrt(norm2)
            slope = np.sum(q / (ev + mu[:, None]), axis=1) * inv_norm ** 3
            mu = np.minimum(np.maximum(mu - (inv_norm - inv_r) / slope, 0.0), hi)
    out[rows] = np.where(np.isfinite(mu), mu, 0.0)
    return out


def _trust_step(Q: np.ndarray, ev: np.ndarray, gq: np.ndarray, radius: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Trust-region step ``−Q (|Λ| + μ)^{-1} Q^T g`` and the decrease its model predicts.

    Parameters
    ----------
    Q : ndarray (F, p, p)
        Hessian eigenvectors.
    ev : ndarray (F, p)
        ``|Λ|``, the eigenvalues' magnitudes.
    gq : ndarray (F, p)
        ``Q^T g``.
    radius : ndarray (F,)
        The radius each step must stay within.

    Returns
    -------
    d, predicted
        Steps (F, p) and ``−(g·d + ½ d^T Q|Λ|Q^T d)`` (F,).
    """
    mu = _trust_region_shift(ev, gq, radius)
    with np.errstate(divide="ignore", invalid="ignore"):
        dq = -gq / (ev + mu[:, None])
    dq = np.where(np.isfinite(dq), dq, 0.0)   # zero gradient and zero curvature: stay
    predicted = -np.sum(gq * dq, axis=1) - 0.5 * np.sum(ev * dq ** 2, axis=1)
    return np.einsum("fij,fj->fi", Q, dq), predicted


def _new_radius(radius: np.ndarray, step_norm: np.ndarray, ratio: np.ndarray) -> np.ndarray:
    """The classical trust-radius update from the gain ratio (actual / predicted).

    Parameters
    ----------
    radius : ndarray
        Current radii.
    step_norm : ndarray
        Norms of the steps just tried.
    ratio : ndarray
        Their gain ratios (−∞ for non-finite trial points).

    Returns
    -------
    ndarray
        Radii: a quarter of the step where the model was poor, doubled (up to 5, the
        largest safe move of a log-scale) where it was good and the step was on the
        boundary.
    """
    grow = (ratio > 0.75) & (step_norm >= 0.99 * radius)
    return np.where(ratio < 0.25, 0.25 * step_norm,
                    np.where(grow, np.minimum(2.0 * radius, _MAX_RADIUS), radius))


def newton_stage(objective: NewtonObjective, x0: np.ndarray, record: Recorder, max_iter: int,
                 rtol: float, radius0: float) -> np.ndarray:
    """Batched trust-region Newton on the soft-max (|eigenvalues| of the Hessian).

    Trial points are valued with one ``eigvalsh``; the gradient and Hessian are
    computed only where a step is accepted and the matrix goes on. A rejected trial is
    retried with a smaller radius and the same Hessian.

    Parameters
    ----------
    objective : NewtonObjective
        The stage's objective.
    x0 : ndarray (F, p)
        Start.
    record : callable
        ``record(rows, lam_max, x)`` on every evaluation (keeps the best bound).
    max_iter : int
        Newton iterations cap.
    rtol : float
        Relative decrease below which (twice in a row) a matrix stops.
    radius0 : float
        Initial trust radius (in the units of x) of every matrix.

    Returns
    -------
    ndarray (F, p)
        The parameters after the last accepted Newton step.
    """
    F = x0.shape[0]
    x = x0.copy()
    rows_all = np.arange(F)
    f, g, lam, Hs = objective.terms(rows_all, x)
    record(rows_all, lam, x)
    active = np.ones(F, dtype=bool)
    slow = np.zeros(F, dtype=int)
    radius = np.full(F, radius0)
    for _ in range(max_iter):
        ia = np.flatnonzero(active)
        if ia.size == 0:
            break
        ev, Q = np.linalg.eigh(Hs[ia])
        ev = np.abs(ev)
        gq = np.einsum("fji,fj->fi", Q, g[ia])
        accepted = np.zeros(ia.size, dtype=bool)
        moved = np.zeros(ia.size, dtype=bool)
        for _trial in range(_MAX_TRIALS):
            todo = np.flatnonzero(~accepted)
            if todo.size == 0:
                break
            it = ia[todo]
            d, predicted = _trust_step(Q[todo], ev[todo], gq[todo], radius[it])
            xt = x[it] + d
            ft, lt = objective.value(it, xt)
            record(it, lt, xt)
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(np.isfinite(ft), (f[it] - ft) / predicted, -np.inf)
            radius[it] = _new_radius(radius[it], np.linalg.norm(d, axis=1), ratio)
            ok = (ratio > 1e-4) & (ft < f[it])
            io = it[ok]
            gain = (f[io] - ft[ok]) / np.maximum(np.abs(f[io]), 1e-300)
            x[io] = xt[ok]
            f[io] = ft[ok]
            slow[io] = np.where(gain < rtol, slow[io] + 1, 0)
            moved[todo[ok]] = True
            # a radius too small to change f any more, or a model that predicts no decrease
            # (zero gradient, e.g. a G parameter that no entry of M feels): converged
            flat = ~(predicted > 1e-15 * np.abs(f[it]))
            stuck = ~ok & ((radius[it] < _MIN_RADIUS) | flat)
            active[it[stuck]] = False
            accepted[todo[ok | stuck]] = True
        active[slow >= 2] = False
        go_on = ia[moved & active[ia]]
        if go_on.size:
            f[go_on], g[go_on], lam[go_on], Hs[go_on] = objective.terms(go_on, x[go_on])
    return x
