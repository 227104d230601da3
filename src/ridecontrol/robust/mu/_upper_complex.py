"""Exact Newton on ``σ̄(D M D⁻¹)`` for all-complex structures with scalar D scalings.

For a structure of complex full blocks and complex 1×1 scalars (no real blocks, so
no G scaling), the D–G upper bound of :mod:`._upper` reduces to

    β = min_x σ₁(M̃(x)),   M̃ = diag(e^{x_L}) M diag(e^{−x_R}),

over one log-scale per block (the last fixed at 0): ``x_L`` repeats each block's
log-scale over the block's rows of M, ``x_R`` over its columns. σ₁(M̃(x)) is convex
in x (Sezginer & Overton 1990), and with few blocks its minimiser is generically a
point where σ₁ is simple (a double σ₁ of a complex matrix family has codimension 3),
so Newton's method on the exact σ₁, with its exact gradient and Hessian, converges
quadratically in a handful of batched evaluations — no soft-max continuation.

Derivatives, from the Hermitian dilation ``A = [[0, M̃], [M̃^H, 0]] = W diag(μ) W^H``
(eigenvalues ±σ_i and zeros; w₁ = W[:, top] belongs to μ₁ = σ₁): with
``Λ_b = diag(P_b, −Q_b)`` (P_b, Q_b the 0/1 diagonals of block b's rows and columns
of M), ``∂_b A = Λ_b A + A Λ_b`` and ``∂²_bc A = Λ_b ∂_c A + ∂_c A Λ_b``. Writing
``ℓ_b = W^H Λ_b w₁`` (so ``ℓ_b,1 = w₁^H Λ_b w₁``, real), first- and second-order
perturbation of the simple eigenvalue μ₁ give

    ∂_b σ₁ = 2 σ₁ ℓ_b,1,
    ∂²_bc σ₁ = 4 σ₁ Σ_j c_j Re(ℓ_b,j conj(ℓ_c,j)),
    c_1 = 1,  c_j = (σ₁ + μ_j)/(σ₁ − μ_j)  (j ≠ 1).

Where σ₁ is double at the optimum (a kink; frequent for structured families such as
the distillation column's), Newton stalls; :func:`coalesce` then runs Gauss–Newton
onto the crossing of the two top singular values and certifies optimality there by
a subgradient test. With one free scale a bracketing 1-D search
(:func:`minimise_convex`) handles kinks and smooth minima alike.
:func:`complex_log_scales` picks the method by the number of free scales; a matrix
none of them certifies is left to the general soft-max path by the caller
(:mod:`._upper`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._optimise import minimise_convex
from ._scaling import ScalarIndex

#: Newton iterations before a matrix is handed to the general path
MAX_ITER: int = 30
#: halvings of the step in the Armijo backtracking (a step that must shrink more heads for a kink,
#: which :func:`coalesce` handles)
_MAX_HALVINGS: int = 5
#: converged when the Newton decrement's predicted gain is below this fraction of σ₁ ...
DECREMENT_RTOL: float = 1e-13
#: ... and the gradient (per unit log-scale) below this fraction of σ₁
GRADIENT_RTOL: float = 1e-6
#: σ₁ counts as double (non-smooth, general path) when σ₁ − σ₂ is below this fraction of σ₁
GAP_RTOL: float = 1e-4
#: Newton iterations, and the gap at which they stop, from where the crossing search ended
POLISH_ITER: int = 30
POLISH_GAP_RTOL: float = 1e-11
#: a double σ₁ is reached when σ₁ − σ₂ is below this fraction of σ₁ (an avoided crossing of a
#: complex family keeps a gap; the bound there is within about the gap of the minimum)
CROSSING_RTOL: float = 1e-9
#: largest move of any log-scale in one step, and the box the log-scales stay in
_MAX_STEP: float = 5.0
_MAX_LOG: float = 50.0


@dataclass(frozen=True)
class SigmaNewtonResult:
    """Result of :func:`sigma_newton` per matrix.

    Parameters
    ----------
    value : ndarray (F,)
        σ₁(M̃(x)) at the returned x: a certified upper bound of μ.
    x : ndarray (F, p)
        Log-scales of the first ``p = n_blocks − 1`` blocks (the last is 0).
    converged : ndarray of bool (F,)
        Where the Newton convergence test (decrement and gradient) was met at a
        simple σ₁.
    """

    value: np.ndarray
    x: np.ndarray
    converged: np.ndarray


def _scale_vectors(si: ScalarIndex) -> np.ndarray:
    """The diagonals of ``Λ_b = diag(P_b, −Q_b)`` of the free blocks, on the dilation space.

    Parameters
    ----------
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    ndarray (p, n + m)
        Row b: 1 on block b's rows of M, −1 on its columns, 0 elsewhere.
    """
    p = si.n_blocks - 1
    return np.concatenate([si.left_onehot[:, :p].T, -si.right_onehot[:, :p].T], axis=1)


def scaled(M: np.ndarray, x: np.ndarray, si: ScalarIndex) -> np.ndarray:
    """``M̃ = diag(e^{x_L}) M diag(e^{−x_R})`` for each matrix of the stack.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x : ndarray (F, p)
        Log-scales of the first ``n_blocks − 1`` blocks.
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    ndarray (F, n, m)
        The scaled matrices.
    """
    logd = np.concatenate([x, np.zeros((x.shape[0], 1))], axis=1)
    return M * np.exp(logd[:, si.left_block][:, :, None] - logd[:, si.right_block][:, None, :])


def sigma_max(M: np.ndarray, x: np.ndarray, si: ScalarIndex) -> np.ndarray:
    """``σ₁(M̃(x))`` (``∞`` where the scaled matrix overflowed).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x : ndarray (F, p)
        Log-scales.
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    ndarray (F,)
        Largest singular values.
    """
    with np.errstate(over="ignore", invalid="ignore"):
        Mt = scaled(M, x, si)
    ok = np.all(np.isfinite(Mt), axis=(1, 2))
    out = np.full(M.shape[0], np.inf)
    if ok.any():
        out[ok] = np.linalg.svd(Mt[ok], compute_uv=False)[:, 0]
    return out


def sigma_terms(M: np.ndarray, x: np.ndarray, si: ScalarIndex
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """σ₁, its gradient and Hessian in the log-scales, and the relative gap σ₁ − σ₂.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices (finite at ``x``).
    x : ndarray (F, p)
        Log-scales.
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    sigma, grad, hess, gap
        Shapes (F,), (F, p), (F, p, p), (F,); ``gap = (σ₁ − μ₂)/σ₁`` with μ₂ the
        second eigenvalue of the dilation (1 where σ₁ = 0).
    """
    Mt = scaled(M, x, si)
    F, n, m = Mt.shape
    A = np.zeros((F, n + m, n + m), dtype=complex)
    A[:, :n, n:] = Mt
    A[:, n:, :n] = np.conj(np.swapaxes(Mt, 1, 2))
    mu, W = np.linalg.eigh(A)
    sigma = mu[:, -1]
    lam_b = _scale_vectors(si)
    w1 = W[:, :, -1]
    ell = np.einsum("fk,bk,fkj->fbj", np.conj(w1), lam_b, W)     # ℓ_b,j = (W^H Λ_b w₁)_j, conj
    grad = 2.0 * sigma[:, None] * ell[:, :, -1].real
    safe = np.where(sigma > 0, sigma, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        c = (sigma[:, None] + mu) / (sigma[:, None] - mu)
    c[:, -1] = 1.0
    c = np.where(np.isfinite(c), c, 0.0)
    hess = 4.0 * sigma[:, None, None] * np.einsum("fbj,fj,fcj->fbc", ell, c, np.conj(ell)).real
    gap = np.where(sigma > 0, (sigma - mu[:, -2]) / safe, 1.0)
    return sigma, grad, 0.5 * (hess + np.swapaxes(hess, 1, 2)), gap


def _newton_direction(grad: np.ndarray, hess: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """``−(|H| + τI)⁻¹ g``, capped at ``_MAX_STEP`` per log-scale.

    The Hessian is positive semi-definite where σ₁ is smooth (convexity); its
    eigenvalues are taken in magnitude and floored at ``τ = 1e-12 σ₁`` so that flat
    directions (decoupled blocks) stay solvable.

    Parameters
    ----------
    grad : ndarray (F, p)
        Gradients.
    hess : ndarray (F, p, p)
        Hessians.
    sigma : ndarray (F,)
        σ₁ (sets the floor).

    Returns
    -------
    ndarray (F, p)
        Steps.
    """
    ev, Q = np.linalg.eigh(hess)
    floor = 1e-12 * np.maximum(sigma, 1e-300)[:, None]
    ev = np.maximum(np.abs(ev), floor)
    gq = np.einsum("fji,fj->fi", Q, grad)
    d = -np.einsum("fij,fj->fi", Q, gq / ev)
    big = np.max(np.abs(d), axis=1)
    return d * np.minimum(1.0, _MAX_STEP / np.maximum(big, 1e-300))[:, None]


def _line_search(M: np.ndarray, si: ScalarIndex, x: np.ndarray, sigma: np.ndarray,
                 d: np.ndarray, slope: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Armijo backtracking (halving) on the exact σ₁ along ``d``, the shorter steps in one batch.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices of the rows searched.
    si : ScalarIndex
        Index vectors of the structure.
    x, sigma : ndarray
        Current points (F, p) and values (F,).
    d, slope : ndarray
        Directions (F, p) and their slopes ``g·d`` (F,).

    Returns
    -------
    x_new, sigma_new, moved
        The accepted points and values (unchanged where no step decreased σ₁), and
        which rows moved.
    """
    moved = np.zeros(x.shape[0], dtype=bool)
    x_new, s_new = x.copy(), sigma.copy()
    todo = np.arange(x.shape[0])
    # the full step for every row, then all the shorter ones at once for the rows that refused it
    for steps in (np.ones(1), 0.5 ** np.arange(1, _MAX_HALVINGS)):
        if todo.size == 0:
            break
        k = steps.size
        rows = np.repeat(todo, k)
        step = np.tile(steps, todo.size)
        xt = np.clip(x[rows] + step[:, None] * d[rows], -_MAX_LOG, _MAX_LOG)
        st = sigma_max(M[rows], xt, si)
        ok = (st <= sigma[rows] + 1e-4 * step * slope[rows]) | (st < sigma[rows] * (1.0 - 1e-15))
        ok = (ok & np.isfinite(st)).reshape(todo.size, k)
        found = ok.any(axis=1)
        pick = np.flatnonzero(found) * k + np.argmax(ok[found], axis=1)   # the longest acceptable step
        hit = todo[found]
        x_new[hit], s_new[hit], moved[hit] = xt[pick], st[pick], True
        todo = todo[~found]
    return x_new, s_new, moved


def sigma_newton(M: np.ndarray, x0: np.ndarray, si: ScalarIndex, max_iter: int = MAX_ITER,
                 gap_rtol: float = GAP_RTOL) -> SigmaNewtonResult:
    """Minimise ``σ₁(diag(e^{x_L}) M diag(e^{−x_R}))`` over the log-scales by Newton's method.

    Every matrix of the stack runs its own damped Newton iteration (exact gradient
    and Hessian, Armijo backtracking on the exact σ₁); they share the batched
    eigen-decompositions. A matrix stops when the Newton decrement predicts a gain
    below ``DECREMENT_RTOL·σ₁`` with a gradient below ``GRADIENT_RTOL·σ₁`` at a
    simple σ₁ (relative gap above ``gap_rtol``) — converged — or when σ₁ is double
    or no step decreases it — not converged.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices of an all-complex structure with scalar D scalings.
    x0 : ndarray (F, p)
        Start (e.g. Osborne balancing or a warm start), ``p = n_blocks − 1``.
    si : ScalarIndex
        Index vectors of the structure.
    max_iter : int
        Iteration cap.
    gap_rtol : float
        Relative gap σ₁ − σ₂ below which a matrix stops as (nearly) double.

    Returns
    -------
    SigmaNewtonResult
        Values (certified bounds at the returned x), log-scales and convergence flags.
    """
    F = M.shape[0]
    x = np.clip(np.asarray(x0, dtype=float).copy(), -_MAX_LOG, _MAX_LOG)
    value = sigma_max(M, x, si)
    bad = ~np.isfinite(value)
    x[bad] = 0.0
    value[bad] = sigma_max(M[bad], x[bad], si) if bad.any() else value[bad]
    converged = np.zeros(F, dtype=bool)
    active = np.isfinite(value)
    converged[value == 0.0] = True
    active &= ~converged
    for _ in range(max_iter):
        ia = np.flatnonzero(active)
        if ia.size == 0:
            break
        sigma, grad, hess, gap = sigma_terms(M[ia], x[ia], si)
        d = _newton_direction(grad, hess, sigma)
        slope = np.einsum("fi,fi->f", d, grad)
        done = ((-0.5 * slope <= DECREMENT_RTOL * sigma)
                & (np.max(np.abs(grad), axis=1) <= GRADIENT_RTOL * sigma) & (gap > gap_rtol))
        converged[ia[done]] = True
        # a converged matrix still takes its (last, quadratically convergent) step
        go = gap > gap_rtol
        active[ia[done | ~go]] = False
        ig = ia[go]
        if ig.size == 0:
            break
        x_new, s_new, moved = _line_search(M[ig], si, x[ig], value[ig], d[go], slope[go])
        x[ig], value[ig] = x_new, s_new
        active[ig[~moved]] = False
    return SigmaNewtonResult(value=value, x=x, converged=converged)


def sigma_gradient(M: np.ndarray, x: np.ndarray, si: ScalarIndex) -> tuple[np.ndarray, np.ndarray]:
    """σ₁(M̃(x)) and a subgradient in the log-scales, from one SVD.

    With top singular vectors u, v of M̃, ``∂_b σ₁ = σ₁ (‖P_b u‖² − ‖Q_b v‖²)``; where
    σ₁ is multiple, any unit pair of its singular subspaces gives an element of the
    subdifferential (σ₁ is convex in x).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x : ndarray (F, p)
        Log-scales.
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    sigma, grad
        Shapes (F,) and (F, p).
    """
    U, s, Vh = np.linalg.svd(scaled(M, x, si))
    p = si.n_blocks - 1
    u2 = np.abs(U[:, :, 0]) ** 2
    v2 = np.abs(Vh[:, 0, :]) ** 2
    grad = s[:, :1] * (u2 @ si.left_onehot[:, :p] - v2 @ si.right_onehot[:, :p])
    return s[:, 0], grad


def _one_scale(M: np.ndarray, x0: np.ndarray, si: ScalarIndex) -> tuple[np.ndarray, np.ndarray]:
    """One free log-scale: :func:`minimise_convex` on σ₁ with its exact slope.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x0 : ndarray (F, 1)
        Starts.
    si : ScalarIndex
        Index vectors of a two-block structure.

    Returns
    -------
    x, converged
        Log-scales (F, 1) and convergence flags (F,).
    """
    def oracle(rows: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        sigma, grad = sigma_gradient(M[rows], t[:, None], si)
        return sigma, grad[:, 0], np.zeros((rows.size, 0))

    br = minimise_convex(oracle, x0[:, 0])
    return br.t[:, None], br.converged


def _cluster_derivatives(M: np.ndarray, x: np.ndarray, si: ScalarIndex
                         ) -> tuple[np.ndarray, np.ndarray]:
    """The top two eigenvalues of the dilation and ``Ã_b = W_c^H ∂_b A W_c`` on them.

    ``Ã_b,ij = ℓ_b,ij (μ_i + μ_j)`` with ``ℓ_b = W_c^H Λ_b W_c`` (module docstring).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x : ndarray (F, p)
        Log-scales.
    si : ScalarIndex
        Index vectors of the structure.

    Returns
    -------
    mu, At
        ``(μ₂, μ₁)`` (F, 2) and the 2×2 derivative blocks (F, p, 2, 2) in that order.
    """
    Mt = scaled(M, x, si)
    F, n, m = Mt.shape
    A = np.zeros((F, n + m, n + m), dtype=complex)
    A[:, :n, n:] = Mt
    A[:, n:, :n] = np.conj(np.swapaxes(Mt, 1, 2))
    mu, W = np.linalg.eigh(A)
    Wc, mc = W[:, :, -2:], mu[:, -2:]
    ell = np.einsum("fki,bk,fkj->fbij", np.conj(Wc), _scale_vectors(si), Wc)
    return mc, ell * (mc[:, None, :, None] + mc[:, None, None, :])


def _coalescence_step(mc: np.ndarray, At: np.ndarray) -> np.ndarray:
    """Gauss–Newton step towards ``μ₁ = μ₂`` of the first-order 2×2 cluster model.

    The model ``C(d) = diag(μ₂, μ₁) + Σ_b d_b Ã_b`` is a multiple of I when
    ``C₂₂ − C₁₁ = 0`` and ``C₁₂ = 0``: three real equations, linear in d, solved in the
    least-squares sense (consistent where the family meets a double σ₁).

    Parameters
    ----------
    mc : ndarray (F, 2)
        ``(μ₂, μ₁)``.
    At : ndarray (F, p, 2, 2)
        Derivative blocks.

    Returns
    -------
    ndarray (F, p)
        Steps.
    """
    J = np.stack([(At[:, :, 1, 1] - At[:, :, 0, 0]).real, 2.0 * At[:, :, 0, 1].real,
                  2.0 * At[:, :, 0, 1].imag], axis=1)                     # (F, 3, p)
    rhs = np.zeros((mc.shape[0], 3))
    rhs[:, 0] = -(mc[:, 1] - mc[:, 0])
    U, sv, Vt = np.linalg.svd(J, full_matrices=False)
    keep = sv > 1e-12 * sv[:, :1]
    coef = np.where(keep, np.einsum("fki,fk->fi", U, rhs) / np.where(keep, sv, 1.0), 0.0)
    return np.einsum("fij,fi->fj", Vt, coef)


def _zero_in_cluster_subdifferential(At: np.ndarray, margin: float = 1e-6) -> np.ndarray:
    """Whether ``0 = (tr(U Ã_b))_b`` for some 2×2 ``U ⪰ 0`` with ``tr U = 1``.

    With ``U = [[1 − u, z], [z̄, u]]``, ``tr(U Ã_b) = a₁₁ + u (a₂₂ − a₁₁) + 2 Re(z̄ a₁₂)``
    is affine in ``y = (u, Re z, Im z)``, and ``U ⪰ 0`` is the ball
    ``‖y − (½, 0, 0)‖ ≤ ½``. So 0 lies in the subdifferential of the (coalesced) top
    eigenvalue iff the affine solution set of the p equations comes within ½ of the
    centre; ``margin`` (relative) allows for the residual coalescence gap.

    Parameters
    ----------
    At : ndarray (F, p, 2, 2)
        Derivative blocks at a (numerically) double σ₁.
    margin : float
        Relative slack on the radius ½.

    Returns
    -------
    ndarray of bool (F,)
        The certificate per matrix.
    """
    a11, a22, a12 = At[:, :, 0, 0].real, At[:, :, 1, 1].real, At[:, :, 0, 1]
    K = np.stack([a22 - a11, 2.0 * a12.real, 2.0 * a12.imag], axis=2)   # (F, p, 3): K y = −a11
    c = np.array([0.5, 0.0, 0.0])
    r = -a11 - K @ c                                                      # K (y − c) = r
    y = np.einsum("fkp,fp->fk", np.linalg.pinv(K, rcond=1e-12), r)       # least-norm y − c
    residual = np.linalg.norm(np.einsum("fpk,fk->fp", K, y) - r, axis=1)
    scale = np.abs(K).max(axis=(1, 2)) + np.abs(a11).max(axis=1)
    return (np.linalg.norm(y, axis=1) <= 0.5 * (1.0 + margin)) & (residual <= 1e-9 * scale)


def coalesce(M: np.ndarray, x0: np.ndarray, si: ScalarIndex, max_iter: int = 12,
             crossing_rtol: float = CROSSING_RTOL) -> tuple[np.ndarray, np.ndarray]:
    """Minimise σ₁ where it is double at the optimum (a kink), by Gauss–Newton on the crossing.

    For structured (e.g. effectively real) families a double σ₁ is met on a set of
    codimension 2, so with two free scales the minimiser is often an isolated
    crossing point. Gauss–Newton on the first-order 2×2 cluster model converges to it
    quadratically; a step is kept only if it lowers σ₁. The result is certified
    optimal when the crossing is reached (relative gap ≤ ``crossing_rtol``) and 0 is in the
    subdifferential there (:func:`_zero_in_cluster_subdifferential`).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x0 : ndarray (F, p)
        Starts near the kink (e.g. where :func:`sigma_newton` stopped).
    si : ScalarIndex
        Index vectors of the structure.
    max_iter : int
        Iteration cap.
    crossing_rtol : float
        Relative gap σ₁ − σ₂ at which the crossing counts as reached (the bound is then
        within about that of the minimum).

    Returns
    -------
    x, certified
        Log-scales (F, p) and the optimality certificates (F,).
    """
    x = x0.copy()
    value = sigma_max(M, x, si)
    certified = np.zeros(M.shape[0], dtype=bool)
    active = np.isfinite(value) & (value > 0)
    for _ in range(max_iter):
        ia = np.flatnonzero(active)
        if ia.size == 0:
            break
        mc, At = _cluster_derivatives(M[ia], x[ia], si)
        crossed = mc[:, 1] - mc[:, 0] <= crossing_rtol * mc[:, 1]
        ok = crossed & _zero_in_cluster_subdifferential(At)
        certified[ia[ok]] = True
        active[ia[crossed]] = False
        ig, d = ia[~crossed], _coalescence_step(mc[~crossed], At[~crossed])
        if ig.size == 0:
            break
        d *= np.minimum(1.0, _MAX_STEP / np.maximum(np.abs(d).max(axis=1), 1e-300))[:, None]
        xt = x[ig] + d
        st = sigma_max(M[ig], xt, si)
        better = st < value[ig]
        x[ig[better]], value[ig[better]] = xt[better], st[better]
        active[ig[~better]] = False
    return x, certified


def complex_log_scales(M: np.ndarray, x0: np.ndarray, si: ScalarIndex,
                       crossing_rtol: float = CROSSING_RTOL) -> tuple[np.ndarray, np.ndarray]:
    """``argmin_x σ₁(diag(e^{x_L}) M diag(e^{−x_R}))`` by the method that suits the block count.

    One free scale (two blocks): the bracketing 1-D minimiser, which handles kinks
    (double σ₁) as well as smooth minima. More: exact Newton (:func:`sigma_newton`),
    which stops at a double σ₁, and then Gauss–Newton onto the crossing
    (:func:`coalesce`).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices of an all-complex structure with scalar D scalings.
    x0 : ndarray (F, p)
        Starts, ``p = n_blocks − 1 ≥ 1``.
    si : ScalarIndex
        Index vectors of the structure.
    crossing_rtol : float
        Passed to :func:`coalesce`.

    Returns
    -------
    x, converged
        Log-scales (F, p) and where the method's convergence test was met (the
        others are for the general path to finish).
    """
    p = si.n_blocks - 1
    if p == 1:
        return _one_scale(M, x0, si)
    res = sigma_newton(M, x0, si)
    x, converged = res.x, res.converged.copy()
    kink = np.flatnonzero(~converged)
    if kink.size:
        x[kink], converged[kink] = coalesce(M[kink], x[kink], si, crossing_rtol=crossing_rtol)
    # an avoided crossing (small but non-zero gap) is smooth: Newton, now let close to it
    near = np.flatnonzero(~converged)
    if near.size:
        again = sigma_newton(M[near], x[near], si, max_iter=POLISH_ITER, gap_rtol=POLISH_GAP_RTOL)
        x[near], converged[near] = again.x, again.converged
    return x, converged
