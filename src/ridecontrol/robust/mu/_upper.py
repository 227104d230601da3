"""Upper bound of the mixed structured singular value by D–G scalings.

Fan, Tits & Doyle (1991): μ(M) ≤ β if there are D = T^H T commuting with Δ and a
Hermitian G (non-zero only on real blocks) with

    M^H D M + j(G M − M^H G) − β² D ≤ 0.

Substituting ``M̃ = T_l M T_r^{-1}`` and ``Ĝ = T_l^{-H} G T_r^{-1}`` this is
``λ_max(H) ≤ β²`` with

    H(T, Ĝ) = M̃^H M̃ + j(Ĝ^H M̃ − M̃^H Ĝ),

so every (T, Ĝ) gives the explicit bound ``β = sqrt(max(λ_max(H), 0))`` and the best
bound is ``inf λ_max(H)`` over the scaling parameters — no LMI solver needed. The
infimum is found by a quasi-Newton (BFGS) descent on a soft-max smoothing of
``λ_max`` with an increasing sharpness (continuation), vectorised over the leading
(frequency) axes: all matrices iterate in lock-step, so one batched ``eigh`` serves
every frequency. Any iterate is a valid bound; the best one met is returned.

All-complex structures whose D scalings are scalars (complex full blocks and 1×1
complex scalars: no G) take a fast path instead, :mod:`._upper_complex`,
which minimises σ̄(D M D⁻¹) itself (a bracketing 1-D search for one free scale,
exact Newton and a crossing search for more); the matrices it cannot certify
optimal go on with the soft-max path from its scalings.

For non-square full blocks Ĝ is ``n × m`` and zero on complex blocks; on a real block
it is a Hermitian ``k × k`` matrix (``Ĝ^H`` is then ``m × n``), which keeps ``H``
Hermitian ``m × m``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ._blocks import BlockStructure
from ._optimise import bfgs_stage
from ._scaling import (ScalarIndex, Scalings, ScalingLayout, build_scalings, hermitian_matrix,
                       reject_non_finite, safe_eigh, scalar_index, scaled_bound_squared,
                       scaling_layout, softmax_of_eigenvalues)
from ._upper_complex import CROSSING_RTOL, complex_log_scales
from ._upper_newton import NewtonObjective, newton_stage, softmax_newton_terms, softmax_value

#: soft-max sharpness relative to the current λ_max, one Newton (or BFGS) run per entry;
#: steps of 100 with a fresh trust radius per stage were the tightest and cheapest measured
SHARPNESS = (1e2, 1e4, 1e6, 1e8, 1e10)
#: Newton iterations of the last (polishing) stage, which only trims the last ~1e-8
POLISH_ITER = 2
#: a Newton stage stops after two steps gaining less than this over the relative sharpness
NEWTON_RTOL = 1e-3
#: trust radius each Newton stage starts from (parameters are log-scales and arcsinh(g))
NEWTON_RADIUS = 1.0
#: continuation of the ``fast`` upper bound (:func:`fast_mu_upper_bound`): sharpness stages and
#: Newton iterations per stage
FAST_SHARPNESS: tuple[float, ...] = (1e2, 1e4, 1e6, 1e8)
FAST_NEWTON_ITER: int = 20
#: ... and the stages that finish, in that mode, what the all-complex fast path could not
#: certify (it leaves near-optimal scalings, so the blunt early stages are skipped)
FAST_FALLBACK_SHARPNESS: tuple[float, ...] = (1e6, 1e8)
#: ... and the relative gap σ₁ − σ₂ at which that path takes a double σ₁ as reached
FAST_CROSSING_RTOL: float = 1e-7


def _softmax_value_and_gradient(M: np.ndarray, x: np.ndarray, layout: ScalingLayout,
                                sharpness: np.ndarray, g_scale: np.ndarray
                                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Soft-max of the eigenvalues of H and its gradient, batched over axis 0.

    ``f = λ_max + log Σ exp(t (λ_i − λ_max)) / t``; with weights ``p_i`` (soft-max of
    ``t λ``) the gradient is ``Σ p_i ∇λ_i`` and ``∇λ_i`` follows from
    ``dλ_i = 2 Re(z_i^H dM̃ v_i) + 2 Im(u_i^H dĜ v_i)``, ``u = M̃ v``,
    ``z = (M̃ − jĜ) v`` (first-order eigenvalue perturbation of H).
    The G parameters enter as ``x_G · g_scale`` so that they are O(1).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Matrices.
    x : ndarray (F, size)
        Scaling parameters, G entries in units of ``g_scale``.
    layout : ScalingLayout
        Parameter layout.
    sharpness : ndarray (F,)
        Absolute soft-max sharpness t.
    g_scale : ndarray (F,)
        Units of the G parameters.

    Returns
    -------
    f, grad, lam_max
        Soft-max value (F,), gradient (F, size), exact λ_max (F,).
    """
    xs = x.copy()
    for gs in layout.g_slices:
        if gs is not None:
            xs[:, gs] *= g_scale[:, None]
    sc = build_scalings(xs, layout)
    Mt = sc.Tl @ M @ sc.Tr_inv
    lam, V, bad = safe_eigh(hermitian_matrix(Mt, sc.G))
    f, p, lam_max = softmax_of_eigenvalues(lam, sharpness)
    grad = _matrix_d_gradient(Mt, V, p, sc, layout, g_scale)
    return reject_non_finite(bad, f, grad, lam_max)


def _matrix_d_gradient(Mt: np.ndarray, V: np.ndarray, p: np.ndarray, sc: Scalings,
                       layout: ScalingLayout, g_scale: np.ndarray) -> np.ndarray:
    """Gradient of the soft-max over the layout's parameters, from the eigenvectors of H.

    Parameters
    ----------
    Mt : ndarray (F, n, m)
        ``M̃ = T_l M T_r^{-1}``.
    V : ndarray (F, m, m)
        The eigenvectors of H as columns.
    p : ndarray (F, m)
        The weights ``∂f/∂λ_i``.
    sc : Scalings
        The scalings at the evaluation point (G in absolute units).
    layout : ScalingLayout
        Parameter layout.
    g_scale : ndarray (F,)
        Units of the G parameters.

    Returns
    -------
    ndarray (F, layout.size)
        ``Σ p_i ∇λ_i``.
    """
    s = layout.structure
    U = Mt @ V
    Z = U - 1j * (sc.G @ V)
    Y = np.conj(np.swapaxes(Mt, -1, -2)) @ Z
    Vp = V * p[:, None, :]
    Al = (U * p[:, None, :]) @ np.conj(np.swapaxes(Z, -1, -2))   # n × n: Σ p u z^H
    Ar = Vp @ np.conj(np.swapaxes(Y, -1, -2))                    # m × m: Σ p v y^H
    Q = Vp @ np.conj(np.swapaxes(U, -1, -2))                     # m × n: Σ p v u^H

    grad = np.zeros((Mt.shape[0], layout.size))
    last = len(s.blocks) - 1
    for i, b in enumerate(s.blocks):
        ds = layout.d_slices[i]
        if b.has_scalar_d:
            if i != last:
                tl = np.trace(Al[:, b.col_slice, b.col_slice], axis1=1, axis2=2)
                tr = np.trace(Ar[:, b.row_slice, b.row_slice], axis1=1, axis2=2)
                grad[:, ds.start] = 2.0 * (tl.real - tr.real)
        else:
            k = b.rows
            P = Al[:, b.col_slice, b.col_slice] - Ar[:, b.row_slice, b.row_slice]
            Tb = sc.Tl[:, b.col_slice, b.col_slice]
            Gam = np.swapaxes(np.linalg.solve(Tb, P), 1, 2)  # dλ = 2 Re Σ dT_pq Γ_pq
            diag = np.arange(k)
            iu = np.triu_indices(k, 1)
            g_diag = 2.0 * (Gam[:, diag, diag] * Tb[:, diag, diag]).real
            g_re = 2.0 * Gam[:, iu[0], iu[1]].real
            g_im = -2.0 * Gam[:, iu[0], iu[1]].imag
            full = np.concatenate([g_diag, g_re, g_im], axis=1)
            grad[:, ds] = full[:, 1:] if i == last else full
        gs = layout.g_slices[i]
        if gs is not None:
            k = b.rows
            Qb = Q[:, b.row_slice, b.col_slice]
            diag = np.arange(k)
            iu = np.triu_indices(k, 1)
            g_diag = 2.0 * Qb[:, diag, diag].imag
            g_sym = 2.0 * (Qb[:, iu[1], iu[0]] + Qb[:, iu[0], iu[1]]).imag
            g_asym = 2.0 * (Qb[:, iu[1], iu[0]] - Qb[:, iu[0], iu[1]]).real
            grad[:, gs] = np.concatenate([g_diag, g_sym, g_asym], axis=1) * g_scale[:, None]
    return grad



def _block_energies(M: np.ndarray, structure: BlockStructure) -> np.ndarray:
    """``‖M_ij‖_F²`` of every block pair (i: output blocks, j: input blocks).

    Parameters
    ----------
    M : ndarray (F, n, m)
        The stack of matrices.
    structure : BlockStructure
        Whose blocks partition the rows and columns of ``M``.

    Returns
    -------
    ndarray (F, n_blocks, n_blocks)
        Squared Frobenius norms of the blocks of ``M``.
    """
    nb = len(structure.blocks)
    N2 = np.empty((M.shape[0], nb, nb))
    for i, bi in enumerate(structure.blocks):
        for j, bj in enumerate(structure.blocks):
            N2[:, i, j] = np.sum(np.abs(M[:, bi.col_slice, bj.row_slice]) ** 2, axis=(1, 2))
    return N2


def _osborne_log_d(N2: np.ndarray, sweeps: int) -> np.ndarray:
    """Gauss–Seidel sweeps of Osborne balancing on the block energies ``N2``.

    Parameters
    ----------
    N2 : ndarray (F, nb, nb)
        Block energies (:func:`_block_energies`).
    sweeps : int
        Number of sweeps.

    Returns
    -------
    ndarray (F, nb)
        Log-scalings, the last block's fixed at 0, clipped to ±30.
    """
    F, nb, _ = N2.shape
    tiny = 1e-300 + 1e-30 * N2.max(axis=(1, 2), initial=0.0)[:, None]
    logd = np.zeros((F, nb))
    off = ~np.eye(nb, dtype=bool)
    for _ in range(sweeps):
        for i in range(nb):
            ed = np.exp(2.0 * logd)
            num = np.sum((ed * N2[:, :, i])[:, off[i]], axis=1)    # Σ_j d_j² ‖M_ji‖²
            den = np.sum((N2[:, i, :] / ed)[:, off[i]], axis=1)    # Σ_j ‖M_ij‖² / d_j²
            logd[:, i] = 0.25 * (np.log(num + tiny[:, 0]) - np.log(den + tiny[:, 0]))
        logd -= logd[:, -1:]
        np.clip(logd, -30.0, 30.0, out=logd)
    return logd


def osborne_start(M: np.ndarray, layout: ScalingLayout, sweeps: int = 8) -> np.ndarray:
    """Initial log-D scalings balancing the block norms of ``M`` (Osborne 1960).

    Minimises ``Σ_ij (d_i/d_j)² ‖M_ij‖_F²`` over the block scalars by Gauss–Seidel
    sweeps, a cheap proxy for ``min σ̄(D M D^{-1})``. G starts at zero, and so do the
    off-diagonal entries of the triangular factors of repeated blocks.

    Parameters
    ----------
    M : ndarray (F, n, m)
        The matrices to balance.
    layout : ScalingLayout
        Where the D parameters sit.
    sweeps : int
        Number of sweeps.

    Returns
    -------
    ndarray (F, size)
        Initial parameters.
    """
    s = layout.structure
    logd = _osborne_log_d(_block_energies(M, s), sweeps)
    x = np.zeros((M.shape[0], layout.size))
    # the last block's d is the fixed reference 1 (its free log-diagonals stay 0)
    for i, b in enumerate(s.blocks[:-1]):
        ds = layout.d_slices[i]
        if b.has_scalar_d:
            x[:, ds.start] = logd[:, i]
        else:
            x[:, ds.start:ds.start + b.rows] = logd[:, i:i + 1]
    return x


@dataclass(frozen=True)
class UpperBound:
    """Upper bound of μ with its certificate.

    Parameters
    ----------
    value : ndarray (F,)
        The bound β = sqrt(max(λ_max(H), 0)).
    x : ndarray (F, size)
        Optimal scaling parameters (G entries in absolute units).
    scalings : Scalings
        ``Tl, Tr, Tr_inv, G`` (Ĝ) at the optimum.
    """

    value: np.ndarray
    x: np.ndarray
    scalings: Scalings


@dataclass(frozen=True)
class _Incumbent:
    """The best certified ``λ_max`` met so far per matrix and its parameters.

    The arrays are updated in place by :meth:`offer` (every iterate is a valid bound).
    """

    lam: np.ndarray
    x: np.ndarray

    def offer(self, rows: np.ndarray, lam: np.ndarray, x_abs: np.ndarray) -> None:
        """Keep ``(lam, x_abs)`` of the matrices ``rows`` where ``lam`` is better.

        Parameters
        ----------
        rows : ndarray of int
            Matrix indices.
        lam : ndarray
            Their ``λ_max``.
        x_abs : ndarray
            Their parameters, G entries in absolute units.
        """
        better = lam < self.lam[rows]
        self.lam[rows[better]] = lam[better]
        self.x[rows[better]] = x_abs[better]


@dataclass(frozen=True)
class _Stage:
    """One continuation stage: its live matrices, sharpness and units of G.

    Parameters
    ----------
    M : ndarray (L, n, m)
        The live matrices (those whose bound is not yet 0).
    live : ndarray of int (L,)
        Their indices in the whole stack.
    sharpness : ndarray (L,)
        Absolute soft-max sharpness.
    g_scale : ndarray (L,)
        Units of the G parameters (G is optimised in units of sqrt(λ), so that all
        parameters are O(1)).
    g_mask : ndarray of bool (size,)
        Which parameters are G entries.
    best : _Incumbent
        Where every evaluated bound is offered.
    """

    M: np.ndarray
    live: np.ndarray
    sharpness: np.ndarray
    g_scale: np.ndarray
    g_mask: np.ndarray
    best: _Incumbent

    def start(self) -> np.ndarray:
        """The incumbent parameters of the live matrices, G in stage units.

        Returns
        -------
        ndarray (L, size)
            Starting point of the stage.
        """
        xs = self.best.x[self.live].copy()
        xs[:, self.g_mask] /= self.g_scale[:, None]
        return xs

    def record(self, rows: np.ndarray, lam: np.ndarray, xs: np.ndarray) -> None:
        """Offer evaluated bounds (parameters in stage units) to the incumbent.

        Parameters
        ----------
        rows : ndarray of int
            Indices among the live matrices.
        lam : ndarray
            Their ``λ_max``.
        xs : ndarray
            Their parameters, G in stage units.
        """
        x_abs = xs.copy()
        x_abs[:, self.g_mask] *= self.g_scale[rows, None]
        self.best.offer(self.live[rows], lam, x_abs)


def _start_point(M: np.ndarray, layout: ScalingLayout, x0: np.ndarray | None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The Osborne start, or the warm start ``x0`` per matrix where it certifies less.

    Parameters
    ----------
    M : ndarray (F, n, m)
        The stack the bound is computed for.
    layout : ScalingLayout
        Where the D and G parameters sit.
    x0 : ndarray (F, size) or None
        Warm start.

    Returns
    -------
    x, lam
        Starting parameters and the squared bounds they certify.
    """
    x = osborne_start(M, layout)
    lam0 = scaled_bound_squared(M, x, layout)
    if x0 is not None:
        lam_w = scaled_bound_squared(M, x0, layout)
        use = lam_w < lam0
        x[use] = x0[use]
        lam0 = np.where(use, lam_w, lam0)
    return x, lam0


def _g_mask(layout: ScalingLayout) -> np.ndarray:
    """Boolean mask of the G parameters in the layout.

    Parameters
    ----------
    layout : ScalingLayout
        Where the D and G parameters sit.

    Returns
    -------
    ndarray of bool (size,)
        True at G entries.
    """
    g_mask = np.zeros(layout.size, dtype=bool)
    for gs in layout.g_slices:
        if gs is not None:
            g_mask[gs] = True
    return g_mask


def _newton_run(stage: _Stage, si: ScalarIndex, iterations: int, rtol: float) -> None:
    """One Newton stage on a scalar-D structure (G parameters as ``arcsinh``).

    Parameters
    ----------
    stage : _Stage
        The stage.
    si : ScalarIndex
        Index vectors of the structure.
    iterations : int
        Newton iteration cap.
    rtol : float
        Stopping tolerance (relative decrease).
    """
    def value(rows: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return softmax_value(stage.M[rows], ys, si, stage.sharpness[rows], stage.g_scale[rows])

    def terms(rows: np.ndarray, ys: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        return softmax_newton_terms(stage.M[rows], ys, si, stage.sharpness[rows],
                                    stage.g_scale[rows])

    def record(rows: np.ndarray, lam: np.ndarray, ys: np.ndarray) -> None:
        xs = ys.copy()
        xs[:, stage.g_mask] = np.sinh(xs[:, stage.g_mask])
        stage.record(rows, lam, xs)

    ys = stage.start()
    ys[:, stage.g_mask] = np.arcsinh(ys[:, stage.g_mask])   # Newton works on g = s·sinh(y)
    newton_stage(NewtonObjective(value, terms), ys, record, iterations, rtol, NEWTON_RADIUS)


def _bfgs_run(stage: _Stage, layout: ScalingLayout, Hinv: np.ndarray, max_iter: int,
              rtol: float) -> None:
    """One BFGS stage on a structure with matrix D scalings.

    Parameters
    ----------
    stage : _Stage
        The stage.
    layout : ScalingLayout
        Parameter layout.
    Hinv : ndarray (F, size, size)
        Inverse-Hessian approximations of the whole stack, carried between stages
        (the live rows are updated in place).
    max_iter : int
        Iteration cap.
    rtol : float
        Stopping tolerance (relative decrease).
    """
    def evaluate(rows: np.ndarray, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return _softmax_value_and_gradient(stage.M[rows], xs, layout, stage.sharpness[rows],
                                           stage.g_scale[rows])

    H_live = Hinv[stage.live]
    bfgs_stage(evaluate, stage.start(), H_live, stage.record, max_iter, rtol=rtol)
    Hinv[stage.live] = H_live


def _softmax_params(M: np.ndarray, layout: ScalingLayout, x: np.ndarray, lam0: np.ndarray,
                    max_iter: int, newton_iter: int, sharpness: Sequence[float]) -> np.ndarray:
    """The general path: soft-max continuation (Newton on scalar-D structures, else BFGS).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Complex matrices.
    layout : ScalingLayout
        Parameter layout of their structure.
    x, lam0 : ndarray
        Starting parameters (F, size) and the squared bounds they certify (F,).
    max_iter, newton_iter : int
        BFGS and Newton iterations per stage (see :func:`mu_upper_bound`).
    sharpness : sequence of float
        Relative sharpness of each stage.

    Returns
    -------
    ndarray (F, size)
        The best parameters met (G entries in absolute units).
    """
    si = scalar_index(layout)
    best = _Incumbent(lam0.copy(), x.copy())
    scale_ref = np.maximum(np.abs(lam0), 1e-300)
    g_mask = _g_mask(layout)
    Hinv = np.broadcast_to(np.eye(layout.size), (M.shape[0], layout.size, layout.size)).copy()
    g_ref = np.sqrt(np.maximum(lam0, 1e-14 * scale_ref))
    for t_rel in sharpness if layout.size > 0 else ():
        live = np.flatnonzero(best.lam > 1e-14 * scale_ref)  # λ ≤ 0 already certifies μ = 0
        if live.size == 0:
            break
        stage = _Stage(M[live], live, t_rel / best.lam[live], g_ref[live], g_mask, best)
        if si is not None:
            last_stage = t_rel == sharpness[-1] and len(sharpness) > 1
            _newton_run(stage, si, POLISH_ITER if last_stage else newton_iter, NEWTON_RTOL / t_rel)
        else:
            _bfgs_run(stage, layout, Hinv, max_iter, 0.03 / t_rel)
    return best.x


def _sigma_params(M: np.ndarray, layout: ScalingLayout, si: ScalarIndex, x: np.ndarray,
                  general: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
                  crossing_rtol: float) -> np.ndarray:
    """All-complex scalar-D structures: exact Newton on σ̄, the general path where it fails.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Complex matrices.
    layout : ScalingLayout
        Parameter layout (log-scales only: no real blocks).
    si : ScalarIndex
        Index vectors of the structure.
    x : ndarray (F, size)
        Starting log-scales.
    general : callable
        ``general(rows, x, lam) -> x_best``: the soft-max path on the matrices ``rows``
        from ``x`` certifying ``lam``.
    crossing_rtol : float
        Relative gap at which a double σ₁ counts as reached.

    Returns
    -------
    ndarray (F, size)
        Log-scales; per matrix handed on, the better of the two paths'.
    """
    out, converged = complex_log_scales(M, x, si, crossing_rtol=crossing_rtol)
    rest = np.flatnonzero(~converged)
    if rest.size:
        lam_fast = scaled_bound_squared(M[rest], out[rest], layout)
        x_gen = general(rest, out[rest], lam_fast)
        lam_gen = scaled_bound_squared(M[rest], x_gen, layout)
        better = lam_gen < lam_fast
        out[rest[better]] = x_gen[better]
    return out


def mu_upper_bound(M: np.ndarray, structure: BlockStructure, *, x0: np.ndarray | None = None,
                   max_iter: int = 600, newton_iter: int = 60,
                   sharpness: Sequence[float] = SHARPNESS,
                   fallback_sharpness: Sequence[float] | None = None,
                   crossing_rtol: float = CROSSING_RTOL) -> UpperBound:
    """Mixed-μ upper bound of each matrix in ``M`` (F, n, m).

    Parameters
    ----------
    M : ndarray (F, n, m)
        Complex matrices.
    structure : BlockStructure
        Block structure.
    x0 : ndarray (F, size), optional
        Warm-start scaling parameters (e.g. from a previous call on nearby matrices);
        the better of it and the Osborne start is used per matrix.
    max_iter : int
        BFGS iterations per sharpness stage (structures with matrix D scalings).
    newton_iter : int
        Newton iterations per sharpness stage (scalar-D structures, exact Hessian);
        the last stage is a short polish of ``POLISH_ITER`` iterations.
    sharpness : sequence of float
        Soft-max sharpness of each stage relative to the current ``λ_max``; the last
        one sets the accuracy (the soft-max exceeds ``λ_max`` by at most
        ``log(m)/t``).
    fallback_sharpness : sequence of float, optional
        All-complex structures with scalar D scalings take the fast path of
        :mod:`._upper_complex` (exact minimisation of σ̄(D M D⁻¹)); the
        matrices it cannot certify optimal go on with the soft-max path from its
        near-optimal scalings, with these stages (default: ``sharpness``).
    crossing_rtol : float
        On that path, the relative gap σ₁ − σ₂ at which a double σ₁ counts as reached
        (the bound is then within about that of the minimum).

    Returns
    -------
    UpperBound
        The bound and its scalings.
    """
    layout = scaling_layout(structure)
    x, lam0 = _start_point(M, layout, x0)
    si = scalar_index(layout)

    def general(rows: np.ndarray, xr: np.ndarray, lam: np.ndarray,
                stages: Sequence[float] = sharpness) -> np.ndarray:
        return _softmax_params(M[rows], layout, xr, lam, max_iter, newton_iter, stages)

    if si is not None and not structure.has_real and layout.size > 0:
        stages = sharpness if fallback_sharpness is None else fallback_sharpness
        x_best = _sigma_params(M, layout, si, x, lambda r, xr, lam: general(r, xr, lam, stages), crossing_rtol)
    else:
        x_best = general(np.arange(M.shape[0]), x, lam0)
    lam = scaled_bound_squared(M, x_best, layout)
    value = np.sqrt(np.maximum(lam, 0.0))
    return UpperBound(value=value, x=x_best, scalings=build_scalings(x_best, layout))


def fast_mu_upper_bound(M: np.ndarray, structure: BlockStructure, *, x0: np.ndarray | None = None) -> UpperBound:
    """:func:`mu_upper_bound` in the fast mode of a D–K loop's intermediate analyses.

    The continuation stops at soft-max sharpness ``FAST_SHARPNESS[-1]`` with
    ``FAST_NEWTON_ITER`` Newton iterations per stage; on all-complex structures a
    double σ̄ counts as reached at relative gap ``FAST_CROSSING_RTOL``. The bound is
    still certified.

    Parameters
    ----------
    M : ndarray (F, n, m)
        Complex matrices.
    structure : BlockStructure
        Block structure.
    x0 : ndarray (F, size), optional
        Warm-start scaling parameters.

    Returns
    -------
    UpperBound
        The bound and its scalings.
    """
    return mu_upper_bound(M, structure, x0=x0, newton_iter=FAST_NEWTON_ITER, sharpness=FAST_SHARPNESS,
                          fallback_sharpness=FAST_FALLBACK_SHARPNESS, crossing_rtol=FAST_CROSSING_RTOL)
