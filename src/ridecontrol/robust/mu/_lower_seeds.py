"""Seeding and choice of the μ lower-bound search, and the check of its Δ.

:func:`verified_lower_bound` picks the search of :mod:`._lower` that suits the
structure (complex power iteration, mixed or real search), seeds its real
directions from the complex power iteration and from the upper bound's certificate,
searches again from seeded random starts where the mixed bound stays far below the
upper one, and keeps a bound only where its Δ makes ``I − M Δ`` singular.
"""

from __future__ import annotations

import numpy as np

from ._blocks import BlockStructure
from ._lower import LowerBound, complex_power_lower, mixed_lower, real_lower, svd_start
from ._scaling import Scalings, hermitian_matrix

#: power iterations per start on all-complex structures, where each matrix stops as soon as
#: it meets its upper bound: the ones still going after 30 iterations gained, on the final
#: stack of the distillation benchmark, 2e-4 at most in 30 more (the bound's 4x4 sets: none)
_COMPLEX_POWER_ITER = 30
#: relative det-residual above which a lower-bound Δ is rejected (and the bound set to 0)
_DET_TOL = 1e-7
#: matrices whose mixed lower bound is below this fraction of the upper bound are searched
#: again from ``_RANDOM_GROUPS`` seeded random start groups (seed ``_RANDOM_SEED``): on the
#: matrices of benchmarks/mu_gap.py where branch and bound proved μ above 1.01·lower
#: (all had lower/upper < 0.9), two groups lifted the bound by up to 5 %
_RETRY_RATIO = 0.9
_RANDOM_GROUPS = 2
_RANDOM_SEED = 14


def _real_starts(cplx: LowerBound, structure: BlockStructure) -> list[np.ndarray]:
    """Real directions q ∈ [-1, 1] from the complexified power-iteration Δ."""
    vals = []
    for b in structure.real_blocks:
        vals.append(cplx.delta[:, b.row_start, b.col_start].real * cplx.value)
    q = np.clip(np.stack(vals, axis=1), -1.0, 1.0)
    # the projected direction, its vertex, and q = 0 (the complex part alone), which
    # always yields a crossing when the complex part can destabilise at all
    return [q, np.where(q >= 0, 1.0, -1.0), np.zeros_like(q)]


def _random_starts(shape: tuple[int, int]) -> list[list[np.ndarray]]:
    """Seeded random start groups of real directions, three starts each.

    Each group holds a random vertex of [-1, 1]^n_real, a random interior point and a
    second vertex; the generator is seeded by ``_RANDOM_SEED``, so a matrix stack
    always gets the same starts.

    Parameters
    ----------
    shape : (int, int)
        ``(F, n_real)``: matrices and real blocks.

    Returns
    -------
    list of list of ndarray (F, n_real)
        ``_RANDOM_GROUPS`` groups.
    """
    rng = np.random.default_rng(_RANDOM_SEED)
    groups = []
    for _ in range(_RANDOM_GROUPS):
        vertex = rng.choice([-1.0, 1.0], shape)
        groups.append([vertex, vertex * rng.uniform(0.0, 1.0, shape), rng.choice([-1.0, 1.0], shape)])
    return groups


def _retry_mixed(M: np.ndarray, structure: BlockStructure, upper: np.ndarray, lb: LowerBound
                 ) -> LowerBound:
    """Search again from random starts where the mixed lower bound is far below the upper.

    Parameters
    ----------
    M : ndarray (F, n, m)
        The matrices.
    structure : BlockStructure
        Their structure (real and complex blocks).
    upper : ndarray (F,)
        Upper bounds.
    lb : LowerBound
        The first search's bounds.

    Returns
    -------
    LowerBound
        The better of the two searches per matrix.
    """
    rows = np.flatnonzero(lb.value < _RETRY_RATIO * upper)
    if rows.size == 0:
        return lb
    again = mixed_lower(M[rows], structure, upper[rows],
                        _random_starts((rows.size, len(structure.real_blocks))))
    better = again.value > lb.value[rows]
    value, delta = lb.value.copy(), lb.delta.copy()
    value[rows[better]] = again.value[better]
    delta[rows[better]] = again.delta[better]
    return LowerBound(value, delta)


def _certificate_starts(Mt: np.ndarray, G: np.ndarray, beta: np.ndarray,
                        structure: BlockStructure) -> list[np.ndarray]:
    """Real directions read off the upper bound's certificate, and their vertex.

    With v the top eigenvector of ``H = M̃^H M̃ + j(Ĝ^H M̃ − M̃^H Ĝ)`` and ``u = M̃ v``, a
    tight bound has a Δ mapping u to v/β (in the scaled coordinates, which Δ commutes
    with); on a real block the best real multiple of it is
    ``q = β Re(u_b^H v_b)/‖u_b‖²``, clipped to [-1, 1].

    Parameters
    ----------
    Mt : ndarray (F, n, m)
        Scaled matrices ``T_l M T_r^{-1}``.
    G : ndarray (F, n, m)
        Scaled G (Ĝ) of the certificate.
    beta : ndarray (F,)
        Upper bounds.
    structure : BlockStructure
        Block structure.

    Returns
    -------
    list of ndarray (F, n_real)
        The clipped direction and its vertex.
    """
    _, V = np.linalg.eigh(hermitian_matrix(Mt, G))
    v = V[:, :, -1]
    u = np.einsum("fij,fj->fi", Mt, v)
    vals = []
    for b in structure.real_blocks:
        ub, vb = u[:, b.col_slice], v[:, b.row_slice]
        num = np.einsum("fi,fi->f", np.conj(ub), vb).real
        vals.append(beta * num / np.maximum(np.sum(np.abs(ub) ** 2, axis=1), 1e-300))
    q = np.clip(np.stack(vals, axis=1), -1.0, 1.0)
    return [q, np.where(q >= 0, 1.0, -1.0)]


def _verify_lower(M: np.ndarray, lb: LowerBound, structure: BlockStructure) -> LowerBound:
    """Keep only lower bounds whose Δ really makes ``I − MΔ`` singular."""
    n = structure.n
    resid = np.linalg.svd(np.eye(n) - M @ lb.delta, compute_uv=False)[:, -1]
    scale = 1.0 + np.linalg.norm(M, 2, axis=(1, 2)) * structure.structured_norm(lb.delta)
    good = (resid <= _DET_TOL * scale) & (lb.value > 0) & (structure.off_structure_norm(lb.delta)
                                                          <= 1e-12 * scale)
    value = np.where(good, lb.value, 0.0)
    delta = np.where(good[:, None, None], lb.delta, 0.0)
    return LowerBound(value, delta)


def _lower_bound(M: np.ndarray, structure: BlockStructure, upper: np.ndarray,
                 sc: Scalings) -> LowerBound:
    """Lower bound by the search that suits the structure (complex, mixed or real).

    The complex power iteration starts from the top singular vectors of ``M`` and of
    the D-scaled ``M̃`` of the upper bound's certificate; for real blocks its result
    and the certificate's top eigenvector seed the real directions of the mixed or
    real search.
    """
    Mt = sc.Tl @ M @ sc.Tr_inv
    starts = [svd_start(M, structure), svd_start(Mt, structure)]
    if not structure.has_real:
        # the power iteration's result is the bound itself: each matrix stops when it meets the upper
        return complex_power_lower(M, structure, starts=starts, target=upper, n_iter=_COMPLEX_POWER_ITER)
    cplx = complex_power_lower(M, structure, starts=starts)
    power_starts = _real_starts(cplx, structure)
    cert_starts = _certificate_starts(Mt, sc.G, upper, structure)
    if structure.has_complex:
        # two start groups of equal size (q = 0 in both), each climbed from its own best start
        lb = mixed_lower(M, structure, upper, [power_starts, cert_starts + power_starts[2:]])
        return _retry_mixed(M, structure, upper, lb)
    return real_lower(M, structure, upper, power_starts + cert_starts)


def verified_lower_bound(M: np.ndarray, structure: BlockStructure, upper: np.ndarray,
                         scalings: Scalings) -> LowerBound:
    """Lower bound of μ by the search that suits the structure, kept only where its Δ is verified.

    Parameters
    ----------
    M : ndarray (F, n, m)
        The matrices.
    structure : BlockStructure
        Their structure.
    upper : ndarray (F,)
        Their upper bounds (the searches stop there).
    scalings : Scalings
        The upper bound's scalings (its certificate seeds the starts).

    Returns
    -------
    LowerBound
        The bound, 0 (with Δ = 0) where ``det(I − M Δ)`` is not small or Δ leaves the structure.
    """
    return _verify_lower(M, _lower_bound(M, structure, upper, scalings), structure)
