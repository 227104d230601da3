"""The D–G scaling parameters of the μ upper bound and the matrices they build.

Shared by :mod:`._upper` (the optimiser) and
:mod:`._upper_newton` (the exact-Hessian steps of scalar-D structures):
the layout of the parameter vector, the scalings ``T_l, T_r, Ĝ`` it encodes, the
Hermitian matrix ``H(T, Ĝ)`` whose ``λ_max`` is the squared bound, the soft-max of its
eigenvalues, and the index vectors of the loop-free scalar-D fast path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._blocks import Block, BlockStructure


@dataclass(frozen=True)
class ScalingLayout:
    """Where each block's scaling parameters sit in the parameter vector.

    Parameters
    ----------
    structure : BlockStructure
        The blocks, in the order their slices follow.
    d_slices : tuple of slice
        Per block, the D parameters (log-scale, or log-diagonal and off-diagonal of
        the triangular factor of a repeated block). The last block's first D
        parameter is fixed to zero to remove the scale invariance ``T → cT``.
    g_slices : tuple of slice or None
        Per block, the G parameters (real blocks only).
    size : int
        Total number of parameters.
    """

    structure: BlockStructure
    d_slices: tuple[slice, ...]
    g_slices: tuple[slice | None, ...]
    size: int


def scaling_layout(structure: BlockStructure) -> ScalingLayout:
    """Lay out the D and G parameters of ``structure``: its :class:`ScalingLayout`.

    Parameters
    ----------
    structure : BlockStructure
        Blocks to lay out: a D slice each, a G slice for each real one.
    """
    pos = 0
    d_slices: list[slice] = []
    last = len(structure.blocks) - 1
    for i, b in enumerate(structure.blocks):
        k = b.rows
        count = 1 if b.has_scalar_d else k * k  # k log-diagonals + k(k-1) off-diagonal reals
        if i == last:
            count -= 1
        d_slices.append(slice(pos, pos + count))
        pos += count
    g_slices: list[slice | None] = []
    for b in structure.blocks:
        if b.is_real:
            g_slices.append(slice(pos, pos + b.rows * b.rows))
            pos += b.rows * b.rows
        else:
            g_slices.append(None)
    return ScalingLayout(structure, tuple(d_slices), tuple(g_slices), pos)


def _block_factor(params: np.ndarray, b: Block, is_last: bool) -> np.ndarray:
    """Upper-triangular factor ``T_b`` (..., k, k) of a repeated block's D = T_b^H T_b.

    Parameters
    ----------
    params : ndarray (..., k²) or (..., k² − 1)
        k log-diagonals (the first omitted for the last block), then the real and the
        imaginary parts of the k(k−1)/2 entries above the diagonal.
    b : Block
        The block.
    is_last : bool
        Whether ``b`` is the structure's last block (its first log-diagonal is 0).

    Returns
    -------
    ndarray (..., k, k)
        ``T_b``, invertible (positive diagonal).
    """
    k = b.rows
    if is_last:  # first log-diagonal fixed at 0
        params = np.concatenate([np.zeros(params.shape[:-1] + (1,)), params], axis=-1)
    T = np.zeros(params.shape[:-1] + (k, k), dtype=complex)
    diag = np.arange(k)
    T[..., diag, diag] = np.exp(params[..., :k])
    iu = np.triu_indices(k, 1)
    n_off = len(iu[0])
    T[..., iu[0], iu[1]] = params[..., k:k + n_off] + 1j * params[..., k + n_off:k + 2 * n_off]
    return T


def _hermitian_block(params: np.ndarray, k: int) -> np.ndarray:
    """Hermitian ``k × k`` matrix from k real diagonal and k(k−1) off-diagonal reals.

    Parameters
    ----------
    params : ndarray (..., k²)
        The diagonal, then the real and the imaginary parts of the entries above it.
    k : int
        Size of the block.

    Returns
    -------
    ndarray (..., k, k)
        The Hermitian matrix.
    """
    G = np.zeros(params.shape[:-1] + (k, k), dtype=complex)
    diag = np.arange(k)
    G[..., diag, diag] = params[..., :k]
    iu = np.triu_indices(k, 1)
    n_off = len(iu[0])
    upper = params[..., k:k + n_off] + 1j * params[..., k + n_off:k + 2 * n_off]
    G[..., iu[0], iu[1]] = upper
    G[..., iu[1], iu[0]] = np.conj(upper)
    return G


@dataclass(frozen=True)
class Scalings:
    """Scaling matrices built from a parameter vector.

    Parameters
    ----------
    Tl : ndarray (..., n, n)
        Left factor, ``D_l = Tl^H Tl``.
    Tr : ndarray (..., m, m)
        Right factor, ``D_r = Tr^H Tr``.
    Tr_inv : ndarray (..., m, m)
        Inverse of ``Tr``.
    G : ndarray (..., n, m)
        Scaled G (Ĝ), zero except on real blocks.
    """

    Tl: np.ndarray
    Tr: np.ndarray
    Tr_inv: np.ndarray
    G: np.ndarray


def build_scalings(x: np.ndarray, layout: ScalingLayout) -> Scalings:
    """Build the scaling matrices from parameters ``x`` (..., size).

    Parameters
    ----------
    x : ndarray
        Parameters, shape ``(..., layout.size)``.
    layout : ScalingLayout
        Parameter layout.

    Returns
    -------
    Scalings
        ``Tl, Tr, Tr_inv, G``.
    """
    s = layout.structure
    lead = x.shape[:-1]
    Tl = np.zeros(lead + (s.n, s.n), dtype=complex)
    Tr = np.zeros(lead + (s.m, s.m), dtype=complex)
    Tr_inv = np.zeros(lead + (s.m, s.m), dtype=complex)
    G = np.zeros(lead + (s.n, s.m), dtype=complex)
    last = len(s.blocks) - 1
    for i, b in enumerate(s.blocks):
        p = x[..., layout.d_slices[i]]
        if b.has_scalar_d:
            logd = p[..., 0] if i != last else np.zeros(lead)
            d = np.exp(logd)[..., None]
            li = np.arange(b.col_start, b.col_start + b.cols)
            ri = np.arange(b.row_start, b.row_start + b.rows)
            Tl[..., li, li] = d
            Tr[..., ri, ri] = d
            Tr_inv[..., ri, ri] = 1.0 / d
        else:
            Tb = _block_factor(p, b, i == last)
            Tl[..., b.col_slice, b.col_slice] = Tb
            Tr[..., b.row_slice, b.row_slice] = Tb
            Tr_inv[..., b.row_slice, b.row_slice] = np.linalg.inv(Tb)
        gs = layout.g_slices[i]
        if gs is not None:
            G[..., b.col_slice, b.row_slice] = _hermitian_block(x[..., gs], b.rows)
    return Scalings(Tl, Tr, Tr_inv, G)


def hermitian_matrix(Mt: np.ndarray, G: np.ndarray) -> np.ndarray:
    """``H = M̃^H M̃ + j(Ĝ^H M̃ − M̃^H Ĝ)``, Hermitian (..., m, m).

    Parameters
    ----------
    Mt : ndarray (..., n, m)
        Scaled matrices ``M̃ = T_l M T_r^{-1}``.
    G : ndarray (..., n, m)
        Scaled G (Ĝ).

    Returns
    -------
    ndarray (..., m, m)
        ``H``, symmetrised so that rounding leaves it exactly Hermitian.
    """
    MtH = np.conj(np.swapaxes(Mt, -1, -2))
    GH = np.conj(np.swapaxes(G, -1, -2))
    X = GH @ Mt
    H = MtH @ Mt + 1j * (X - np.conj(np.swapaxes(X, -1, -2)))
    return 0.5 * (H + np.conj(np.swapaxes(H, -1, -2)))


def scaled_bound_squared(M: np.ndarray, x: np.ndarray, layout: ScalingLayout) -> np.ndarray:
    """``λ_max(H)`` for parameters ``x``: the squared upper bound they certify.

    Parameters
    ----------
    M : ndarray (..., n, m)
        The matrices.
    x : ndarray (..., size)
        Scaling parameters.
    layout : ScalingLayout
        Parameter layout.

    Returns
    -------
    ndarray (...,)
        ``λ_max`` (may be negative when μ = 0 is certified).
    """
    sc = build_scalings(x, layout)
    Mt = sc.Tl @ M @ sc.Tr_inv
    return np.linalg.eigvalsh(hermitian_matrix(Mt, sc.G))[..., -1]



def safe_eigh(H: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``eigh`` of a stack, with non-finite matrices (overflowed trial steps) flagged.

    Parameters
    ----------
    H : ndarray (F, m, m)
        Hermitian matrices.

    Returns
    -------
    lam, V, bad
        Ascending eigenvalues (F, m), eigenvectors (F, m, m), and the flag (F,) of the
        matrices that had a non-finite entry (decomposed as the identity instead).
    """
    H, bad = finite_or_identity(H)
    lam, V = np.linalg.eigh(H)
    return lam, V, bad


def finite_or_identity(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Replace the matrices of a stack that have a non-finite entry by the identity.

    Parameters
    ----------
    H : ndarray (F, m, m)
        Matrices (non-finite after an overflowed trial step).

    Returns
    -------
    H, bad
        The cleaned stack and the flag (F,) of the replaced matrices.
    """
    bad = ~np.all(np.isfinite(H), axis=(1, 2))
    if bad.any():
        H = np.where(bad[:, None, None], np.eye(H.shape[1]), H)
    return H, bad


def softmax_of_eigenvalues(lam: np.ndarray, sharpness: np.ndarray
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Soft-max ``f = λ_max + log Σ exp(t (λ_i − λ_max)) / t`` and its weights.

    Parameters
    ----------
    lam : ndarray (F, m)
        Ascending eigenvalues.
    sharpness : ndarray (F,)
        Absolute sharpness t.

    Returns
    -------
    f, weights, lam_max
        Soft-max (F,), weights ``p_i = ∂f/∂λ_i`` (F, m) summing to 1, and ``λ_max`` (F,).
    """
    lam_max = lam[:, -1]
    w = np.exp(sharpness[:, None] * (lam - lam_max[:, None]))
    wsum = w.sum(axis=1)
    f = lam_max + np.log(wsum) / sharpness
    return f, w / wsum[:, None], lam_max


def reject_non_finite(bad: np.ndarray, f: np.ndarray, grad: np.ndarray, lam: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mark flagged evaluations as infinitely bad so that the line search backtracks.

    Parameters
    ----------
    bad : ndarray of bool (F,)
        Evaluations to reject (see :func:`safe_eigh`).
    f : ndarray (F,)
        Objective values.
    grad : ndarray (F, p)
        Gradients.
    lam : ndarray (F,)
        ``λ_max`` values.

    Returns
    -------
    f, grad, lam
        With ``f = lam = ∞`` and ``grad = 0`` where ``bad``.
    """
    if bad.any():
        f = np.where(bad, np.inf, f)
        lam = np.where(bad, np.inf, lam)
        grad = np.where(bad[:, None], 0.0, grad)
    return f, grad, lam


@dataclass(frozen=True)
class ScalarIndex:
    """Index vectors of a structure whose D scalings are all scalars (the fast path).

    Parameters
    ----------
    left_block : ndarray of int (n,)
        Block of each row of M.
    right_block : ndarray of int (m,)
        Block of each column of M.
    left_onehot : ndarray (n, n_blocks)
        One-hot rows of ``left_block``.
    right_onehot : ndarray (m, n_blocks)
        One-hot rows of ``right_block``.
    g_rows : ndarray of int (n_real,)
        ``n``-space index of each real 1×1 block.
    g_cols : ndarray of int (n_real,)
        ``m``-space index of each real 1×1 block.
    n_blocks : int
        Number of blocks.
    """

    left_block: np.ndarray
    right_block: np.ndarray
    left_onehot: np.ndarray
    right_onehot: np.ndarray
    g_rows: np.ndarray
    g_cols: np.ndarray
    n_blocks: int


def scalar_index(layout: ScalingLayout) -> ScalarIndex | None:
    """Fast-path index vectors, or None if some block needs a matrix D.

    Parameters
    ----------
    layout : ScalingLayout
        Parameter layout.

    Returns
    -------
    ScalarIndex or None
        Index vectors when every block has a scalar D (then every real block is 1×1).
    """
    s = layout.structure
    if not all(b.has_scalar_d for b in s.blocks):
        return None
    nb = len(s.blocks)
    left = np.empty(s.n, dtype=int)
    right = np.empty(s.m, dtype=int)
    for i, b in enumerate(s.blocks):
        left[b.col_slice] = i
        right[b.row_slice] = i
    real = [b for b in s.blocks if b.is_real]
    return ScalarIndex(left, right, np.eye(nb)[left], np.eye(nb)[right],
                       np.array([b.col_start for b in real], dtype=int),
                       np.array([b.row_start for b in real], dtype=int), nb)
