"""Mixed-μ upper bound tightened by branch and bound on the real parameters.

The D–G upper bound of :func:`ridecontrol.robust.mu.mussv` can lie a few per cent above μ
when a structure has real scalars (a median 5.7 % on the random mixed set of
``benchmarks/mu_gap.py``). Branch and bound over the real parameters removes most of
that gap. The maths, with ``‖Δ‖`` the largest block norm and 𝚫 the block structure:

**1. The level test.** μ(M) = 1 / min{‖Δ‖ : Δ ∈ 𝚫, det(I − MΔ) = 0} (μ = 0 if no Δ
makes ``I − MΔ`` singular). The set of Δ ∈ 𝚫 with ‖Δ‖ ≤ 1/β is closed and bounded, so
the minimum is attained and, for β > 0,

    μ(M) ≥ β  ⟺  some Δ ∈ 𝚫 with ‖Δ‖ ≤ 1/β makes I − MΔ singular.

Write δ = q/β for the real parameters (q ∈ [−1, 1]^r, the *unit box*) and Δ_c/β for
the complex blocks (‖Δ_c‖ ≤ 1).

**2. Union of sub-boxes.** If the unit box is the union of sub-boxes S_1, …, S_K, the
ball ‖Δ‖ ≤ 1/β is the union of the sets B_β(S_k) in which q ∈ S_k. So no Δ in the
ball is singular iff none is in any B_β(S_k): at a fixed level, **μ over the union is
the max over the boxes**, and every box must be cleared for μ(M) < β.

**3. Recentring by an LFT.** A sub-box with centre c and half-widths w (in units of
1/β) is q = c + w·s, s ∈ [−1, 1]^r. With C (m × n) the block-diagonal matrix holding
c_j/β·I on the real blocks and zero elsewhere, and W (m × m) the diagonal matrix holding
w_j/β on the rows of the real blocks and 1/β on the rows of the complex ones, every Δ
of B_β(S) is ``Δ = C + W Δ_N`` with Δ_N ∈ 𝚫, ‖Δ_N‖ ≤ 1 (and conversely), and

    det(I − MΔ) = det(I − MC) · det(I − N Δ_N),   N = (I − MC)^{-1} M W.

If det(I − MC) ≠ 0, B_β(S) holds a singular Δ iff μ(N) ≥ 1. Hence an upper bound
μ̄(N) < 1 clears the box, and if every box of a cover is cleared then **μ(M) < β: β is
a valid upper bound**. (If det(I − MC) = 0 the centre itself is a destabilising Δ with
‖Δ‖ ≤ 1/β, so μ(M) ≥ β; a nearly singular I − MC cannot be cleared reliably and its
box is split.)

**4. The level β.** The boxes are in units of 1/β, so one cover of the unit box
serves every level, but N depends on β through C and W, and not as 1/β: only for the
central box (c = 0) is N = M W₀/β, with μ(N) = μ(M W₀)/β by the homogeneity
μ(xM) = |x|μ(M). So the D–G bounds of the boxes at one level do not rescale to another,
and the max over boxes of μ̄(N) is a certificate only at its own level: the upper bound
returned is the smallest level β at which a whole cover was cleared (or the plain D–G
bound). The levels tried are β = (1 + rel_tol)·lower first; if the box budget of that
attempt runs out, the geometric mean of the failed level and the best proved one
(initially the plain D–G bound), and so on. In floating point a box counts as cleared
only if μ̄(N) < 1 − 1e-9, and only if cond(I − MC) ≤ 1e6, so that the rounding of the
solve forming N (≲ cond·eps ≈ 2e-10 relative) stays inside that margin.

**5. Lower bounds.** Any Δ_N that makes I − NΔ_N singular gives the destabilising
``Δ = C + W Δ_N`` of M, so μ(M) ≥ 1/‖C + W Δ_N‖ whatever box it came from. Each
generation runs mussv's lower bound on the open box with the largest upper bound of
each matrix, and the real directions of all box centres are tried alone
(:func:`centre_lower`); a lower bound that reaches the level (μ(N) ≥ 1) disproves it,
and the search restarts at (1 + rel_tol) times the new lower bound. Every Δ is checked as
mussv checks its own: the smallest singular value of I − MΔ must be ≤ 1e-7·(1 + ‖M‖‖Δ‖).

An open box is halved along the real parameter with the largest loop gain
``‖N[rows_j, :]‖·‖N[:, cols_j]‖`` in its N (:func:`split_scores`); on the random mixed
set this took a quarter fewer boxes than halving the widest parameter.

References: M.P. Newlin, P.M. Young, "Mixed μ problems and branch and bound
techniques", Int. J. Robust Nonlinear Control 7, 1997; A. Packard, J.C. Doyle, "The
complex structured singular value", Automatica 29(1), 1993 (the definition of μ).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ...errors import InputError
from ._blocks import BlockStructure, check_matrix, parse_blocks
from ._mussv import MuResult, mussv

__all__ = ["BranchResult", "box_matrices", "box_perturbation", "centre_lower", "halve", "mu_branch_and_bound",
           "split_scores"]

#: a box is cleared when the D–G bound of its N is below this: a margin for the rounding of
#: the solve that forms N (relative error ≲ cond(I − MC)·eps ≤ 1e6 · 2.2e-16 ≈ 2e-10)
CLEAR_BELOW = 1.0 - 1e-9
#: condition number of I − MC above which a box is not analysed but split
MAX_RECENTRE_COND = 1e6
#: relative det-residual a destabilising Δ must meet (as mussv's own check)
DET_TOL = 1e-7
#: the lower bound of the worst box is searched every this many generations of an attempt
#: (from its first): it costs about ten box upper bounds, and most gains came in generation 0
LOWER_EVERY = 3
#: fewest boxes an attempt at a new level is given
MIN_ATTEMPT = 8


@dataclass(frozen=True)
class BranchResult:
    """Bounds of μ from branch and bound on the real parameters, per matrix of a stack.

    Parameters
    ----------
    upper : ndarray (...,)
        Upper bound: the smallest level at which every box of a cover of the real
        parameters was cleared, or the plain D–G bound if none was (module docstring).
    lower : ndarray (...,)
        Achieved lower bound, the best of mussv's and of the boxes'.
    delta : ndarray (..., m, n)
        A Δ of the structure with ``‖Δ‖ = 1/lower`` and ``det(I − MΔ) ≈ 0`` (zero where
        ``lower`` is 0).
    plain_upper : ndarray (...,)
        mussv's D–G upper bound of ``M``, which ``upper`` never exceeds.
    boxes : ndarray (...,) of int
        Box upper bounds computed (0 where no branching was needed).
    converged : ndarray (...,) of bool
        ``upper ≤ (1 + rel_tol)·lower`` (or ``upper`` is 0).
    structure : BlockStructure
        The parsed block structure.
    """

    upper: np.ndarray
    lower: np.ndarray
    delta: np.ndarray
    plain_upper: np.ndarray
    boxes: np.ndarray
    converged: np.ndarray
    structure: BlockStructure


def _real_expansion(structure: BlockStructure, values: np.ndarray, rest: float) -> np.ndarray:
    """Per-row (m-space) diagonal: ``values[:, j]`` on real block j's rows, ``rest`` elsewhere."""
    out = np.full((values.shape[0], structure.m), rest, dtype=float)
    for j, b in enumerate(structure.real_blocks):
        out[:, b.row_slice] = values[:, j:j + 1]
    return out


def _centre_matrix(structure: BlockStructure, beta: float, centres: np.ndarray) -> np.ndarray:
    """C (B, m, n): ``c_j/β·I`` on the real blocks, zero elsewhere."""
    C = np.zeros((centres.shape[0], structure.m, structure.n))
    for j, b in enumerate(structure.real_blocks):
        C[:, b.row_slice, b.col_slice] = (centres[:, j] / beta)[:, None, None] * np.eye(b.rows)
    return C


def box_matrices(M: np.ndarray, structure: BlockStructure, beta: float, centres: np.ndarray,
                 widths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``N = (I − MC)^{-1} M W`` of each sub-box of the real parameters at level β.

    Parameters
    ----------
    M : ndarray (n, m)
        The matrix.
    structure : BlockStructure
        Its block structure (with r real blocks).
    beta : float
        The level: the real parameters range over [−1/β, 1/β], the complex blocks over
        the ball of radius 1/β.
    centres, widths : ndarray (B, r)
        Centres and half-widths of the boxes, in units of 1/β.

    Returns
    -------
    N : ndarray (B, n, m)
        The matrices whose μ decides each box (μ(N) ≥ 1: the box holds a destabilising
        Δ); zero where ``ok`` is False.
    ok : ndarray (B,) of bool
        False where ``I − MC`` has a condition number above ``MAX_RECENTRE_COND`` (the
        box cannot be cleared and must be split).
    """
    C = _centre_matrix(structure, beta, centres)
    w = _real_expansion(structure, widths / beta, 1.0 / beta)
    A = np.eye(structure.n)[None] - M[None] @ C
    ok = np.linalg.cond(A) < MAX_RECENTRE_COND
    N = np.zeros((centres.shape[0], structure.n, structure.m), dtype=complex)
    if ok.any():
        N[ok] = np.linalg.solve(A[ok], M[None] * w[ok][:, None, :])
    return N, ok


def box_perturbation(structure: BlockStructure, beta: float, centres: np.ndarray, widths: np.ndarray,
                     delta_n: np.ndarray) -> np.ndarray:
    """``Δ = C + W Δ_N``: a perturbation of a box's N mapped back to one of M.

    Parameters
    ----------
    structure : BlockStructure
        The block structure.
    beta : float
        The level of the boxes.
    centres, widths : ndarray (B, r)
        The boxes, in units of 1/β.
    delta_n : ndarray (B, m, n)
        Perturbations of the boxes' N, in the structure.

    Returns
    -------
    ndarray (B, m, n)
        The perturbations of M: ``det(I − MΔ) = det(I − MC) det(I − N Δ_N)``.
    """
    w = _real_expansion(structure, widths / beta, 1.0 / beta)
    return _centre_matrix(structure, beta, centres) + w[:, :, None] * delta_n


def halve(centres: np.ndarray, widths: np.ndarray, scores: np.ndarray | None = None
          ) -> tuple[np.ndarray, np.ndarray]:
    """Split every box into two along its widest parameter (or its highest-scoring one).

    Parameters
    ----------
    centres, widths : ndarray (B, r)
        The boxes.
    scores : ndarray (B, r), optional
        Split along the parameter of the largest score instead of the widest.

    Returns
    -------
    centres, widths : ndarray (2B, r)
        The lower halves, then the upper halves.
    """
    j = np.argmax(widths if scores is None else scores, axis=1)
    rows = np.arange(centres.shape[0])
    w = widths.copy()
    w[rows, j] /= 2.0
    lo, hi = centres.copy(), centres.copy()
    lo[rows, j] -= w[rows, j]
    hi[rows, j] += w[rows, j]
    return np.concatenate([lo, hi]), np.concatenate([w, w])


def _destabilising(M: np.ndarray, delta: np.ndarray, structure: BlockStructure) -> np.ndarray:
    """Lower bounds ``1/‖Δ‖`` of the Δ (B, m, n) that make ``I − MΔ`` singular, else 0."""
    size = structure.structured_norm(delta)
    resid = np.linalg.svd(np.eye(structure.n)[None] - M[None] @ delta, compute_uv=False)[:, -1]
    good = (size > 0) & (resid <= DET_TOL * (1.0 + np.linalg.norm(M, 2) * size))
    return np.where(good, 1.0 / np.where(size > 0, size, 1.0), 0.0)


@dataclass
class _Search:
    """The branch-and-bound state of one matrix."""

    M: np.ndarray
    lower: float
    delta: np.ndarray
    upper: float
    r: int
    rel_tol: float
    max_boxes: int
    failed: float = 0.0          # highest level whose attempt ran out of boxes
    used: int = 0                # box upper bounds computed, all attempts
    beta: float = 0.0
    budget: int = 0              # boxes the current attempt may still use
    generation: int = 0          # generations of the current attempt so far
    centres: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    widths: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    done: bool = False

    def target(self) -> float:
        """The level that would prove ``upper ≤ (1 + rel_tol)·lower``."""
        return (1.0 + self.rel_tol) * self.lower if self.lower > 0 else 0.5 * self.upper

    def converged(self) -> bool:
        """Upper bound within the tolerance of the lower (or zero)."""
        return self.upper == 0.0 or self.upper <= (1.0 + self.rel_tol) * self.lower * (1 + 1e-12)

    def start_attempt(self) -> None:
        """Choose the next level and reset the cover to the unit box, or finish."""
        remaining = self.max_boxes - self.used
        lo = max(self.target(), self.failed)
        if self.converged() or remaining < MIN_ATTEMPT or \
                (self.failed >= self.target() and self.upper <= lo * (1.0 + 0.25 * self.rel_tol)):
            self.done = True                  # within tolerance, out of boxes, or bracket too narrow
            return
        self.beta = self.target() if self.failed < self.target() else float(np.sqrt(lo * self.upper))
        self.budget = remaining if remaining < 2 * MIN_ATTEMPT else remaining // 2
        self.centres, self.widths = np.zeros((1, self.r)), np.ones((1, self.r))
        self.generation = 0

    def offer_lower(self, value: float, delta: np.ndarray) -> bool:
        """Keep a better lower bound; if it reaches the level, restart above it (returns True)."""
        if value <= self.lower:
            return False
        self.lower, self.delta = value, delta
        if value < self.beta:
            return False
        self.failed = 0.0
        self.start_attempt()
        return True


def _run_searches(searches: list[_Search], structure: BlockStructure,
                  blocks: Sequence[Sequence[int]] | np.ndarray) -> None:
    """Branch every matrix's search, one generation of boxes at a time, until each is done."""
    for s in searches:
        if not structure.real_blocks:
            s.done = True
        else:
            s.start_attempt()
    while active := [s for s in searches if not s.done]:
        _generation(active, structure, blocks)


def mu_branch_and_bound(M: np.ndarray, blocks: Sequence[Sequence[int]] | np.ndarray, *,
                        rel_tol: float = 0.01, max_boxes: int = 400,
                        base: MuResult | None = None) -> BranchResult:
    """Bounds of mixed μ with the upper bound tightened by branch and bound.

    The real parameters are split into boxes; each box is recentred by an LFT to a
    unit box and cleared by the D–G upper bound (module docstring for the proof that
    the result is a valid upper bound). Structures without real blocks, and matrices
    whose mussv bounds already meet ``rel_tol``, are returned as mussv gives them.

    Parameters
    ----------
    M : array_like, shape (..., n, m)
        One complex matrix or a stack.
    blocks : sequence of [a, b] pairs
        Block structure in MATLAB ``mussv`` convention (see :func:`mussv`).
    rel_tol : float
        Stop when ``upper ≤ (1 + rel_tol)·lower``; the first level tried is
        ``(1 + rel_tol)·lower``.
    max_boxes : int
        Box upper bounds each matrix may use over all its attempts (each attempt at a
        new level may use at most half of what is left).
    base : MuResult, optional
        ``mussv(M, blocks)`` if already computed (with its lower bound).

    Returns
    -------
    BranchResult
        Bounds with ``M``'s leading shape.

    Raises
    ------
    InputError
        If ``rel_tol`` is not positive, ``max_boxes`` is below 1, or ``blocks``/``M``
        are malformed (as :func:`mussv`).

    Examples
    --------
    >>> import numpy as np
    >>> r = mu_branch_and_bound(np.array([[0.5, 2.0], [-2.0, 0.5]]), [[-1, 0], [-1, 0]])
    >>> bool(r.upper >= r.lower), bool(r.upper <= r.plain_upper)
    (True, True)
    """
    if not rel_tol > 0:
        raise InputError("rel_tol", f"must be positive, got {rel_tol}")
    if max_boxes < 1:
        raise InputError("max_boxes", f"must be at least 1, got {max_boxes}")
    structure = parse_blocks(blocks)
    A = check_matrix(M, structure)
    lead = A.shape[:-2]
    flat = A.reshape((-1, structure.n, structure.m))
    if flat.shape[0] == 0:
        empty = np.zeros(lead)
        return BranchResult(upper=empty, lower=empty, delta=np.zeros(lead + (structure.m, structure.n), dtype=complex),
                            plain_upper=empty, boxes=np.zeros(lead, dtype=int), converged=np.ones(lead, dtype=bool),
                            structure=structure)
    if base is None or np.shape(base.upper) != lead or base.structure != structure:
        base = mussv(flat, blocks)
    up0 = np.asarray(base.upper, dtype=float).reshape(-1)
    lo0 = np.asarray(base.lower, dtype=float).reshape(-1)
    d0 = np.asarray(base.delta).reshape((-1, structure.m, structure.n))
    r = len(structure.real_blocks)
    searches = [_Search(flat[k], float(lo0[k]), d0[k], float(up0[k]), r, rel_tol, max_boxes)
                for k in range(flat.shape[0])]
    _run_searches(searches, structure, blocks)
    upper = np.array([s.upper for s in searches])
    lower = np.array([s.lower for s in searches])

    def shaped(a: np.ndarray) -> np.ndarray:
        return a.reshape(lead + a.shape[1:])

    return BranchResult(upper=shaped(upper), lower=shaped(lower),
                        delta=shaped(np.stack([s.delta for s in searches])),
                        plain_upper=shaped(up0), boxes=shaped(np.array([s.used for s in searches])),
                        converged=shaped(np.array([s.converged() for s in searches])), structure=structure)


def _generation(active: list[_Search], structure: BlockStructure,
                blocks: Sequence[Sequence[int]] | np.ndarray) -> None:
    """Bound every open box of every active search once, then clear, split or restart.

    All boxes of all searches share one batched mussv call for their upper bounds, and
    the worst analysable box of each search one call for its lower bound.

    Parameters
    ----------
    active : list of _Search
        The searches still running; updated in place.
    structure : BlockStructure
        The block structure.
    blocks : sequence of [a, b] pairs
        The same structure in mussv's convention.
    """
    parts = [box_matrices(s.M, structure, s.beta, s.centres, s.widths) for s in active]
    ok_all = np.concatenate([ok for _, ok in parts])
    N_all = np.concatenate([N for N, _ in parts])
    bound = np.full(N_all.shape[0], np.inf)
    if ok_all.any():
        bound[ok_all] = mussv(N_all[ok_all], blocks, lower=False, fast=True).upper
    bounds, picks, offset = [], [], 0
    for s, (N, ok) in zip(active, parts):
        b = bound[offset:offset + N.shape[0]]
        bounds.append(b)
        s.used += N.shape[0]
        s.budget -= N.shape[0]
        candidates = np.flatnonzero(ok & (b >= CLEAR_BELOW))
        if candidates.size and s.generation % LOWER_EVERY == 0:
            picks.append((s, int(candidates[np.argmax(b[candidates])]), offset))
        offset += N.shape[0]
    best: dict[int, tuple[float, np.ndarray]] = {}
    for s in active:                          # real directions through the box centres
        value, delta = centre_lower(s.M, structure, s.centres)
        if value > 0:
            best[id(s)] = (value, delta)
    if picks:
        low = mussv(np.stack([N_all[off + i] for _, i, off in picks]), blocks, fast=True)
        for (s, i, _), value, dn in zip(picks, low.lower, low.delta):
            if value > 0:
                delta = box_perturbation(structure, s.beta, s.centres[i:i + 1], s.widths[i:i + 1], dn[None])
                value = float(_destabilising(s.M, delta, structure)[0])
                if value > best.get(id(s), (0.0, None))[0]:
                    best[id(s)] = (value, delta[0])
    restarted = set()
    for s in active:
        if id(s) in best and s.offer_lower(*best[id(s)]):
            restarted.add(id(s))
    for s, b, (N, _) in zip(active, bounds, parts):
        if id(s) not in restarted:
            _advance(s, b, split_scores(N, structure, s.widths))


def _advance(s: _Search, bound: np.ndarray, scores: np.ndarray | None) -> None:
    """Clear the boxes of one generation of ``s``: prove its level, split the rest or give up.

    Parameters
    ----------
    s : _Search
        The search; updated in place.
    bound : ndarray (B,)
        Upper bounds of μ(N) of its boxes (inf where a box could not be analysed).
    scores : ndarray (B, r) or None
        Split scores of the boxes (None: split the widest parameter).
    """
    open_ = bound >= CLEAR_BELOW
    if not open_.any():                       # every box cleared: μ < β
        s.upper = min(s.upper, s.beta)
        s.start_attempt()
        return
    centres, widths = halve(s.centres[open_], s.widths[open_], None if scores is None else scores[open_])
    if centres.shape[0] > s.budget:           # out of boxes at this level
        s.failed = max(s.failed, s.beta)
        s.start_attempt()
        return
    s.centres, s.widths = centres, widths
    s.generation += 1


def centre_lower(M: np.ndarray, structure: BlockStructure, centres: np.ndarray
                 ) -> tuple[float, np.ndarray | None]:
    """Best lower bound from the real directions of the box centres.

    With Q the real-block matrix of a centre c (``c_j I`` on real block j, zero on the
    complex blocks), every real eigenvalue λ ≠ 0 of MQ gives the destabilising
    ``Δ = Q/λ`` (``det(I − MQ/λ) = 0``) of size ``max|c_j|/|λ|``, so μ ≥ |λ|/max|c_j|.
    It finds the real parameters that act alone, which the mixed search can miss (for
    ``M = diag(2, 0.5)`` with a real and a complex scalar it returns 0.5, μ being 2).

    Parameters
    ----------
    M : ndarray (n, m)
        The matrix.
    structure : BlockStructure
        Its block structure.
    centres : ndarray (B, r)
        Box centres (any units: only their directions matter).

    Returns
    -------
    value : float
        The best verified lower bound (0 if none).
    delta : ndarray (m, n) or None
        Its Δ.
    """
    size = np.max(np.abs(centres), axis=1)
    keep = size > 0
    if not keep.any():
        return 0.0, None
    Q = _centre_matrix(structure, 1.0, centres[keep])
    lam = np.linalg.eigvals(M[None] @ Q)
    real = (np.abs(lam.imag) <= 1e-9 * np.abs(lam)) & (np.abs(lam) > 0)
    score = np.where(real, np.abs(lam), 0.0) / size[keep][:, None]
    i, k = np.unravel_index(np.argmax(score), score.shape)
    if score[i, k] <= 0:
        return 0.0, None
    delta = Q[i:i + 1] / lam[i, k].real
    return float(_destabilising(M, delta, structure)[0]), delta[0]


def split_scores(N: np.ndarray, structure: BlockStructure, widths: np.ndarray) -> np.ndarray:
    """How strongly each real parameter of a box enters its N.

    ``‖N[rows_j, :]‖·‖N[:, cols_j]‖`` for real block j (the loop gain through δ_j,
    unchanged by the D scaling of that block); the half-widths where N is zero.

    Parameters
    ----------
    N : ndarray (B, n, m)
        The boxes' matrices (:func:`box_matrices`).
    structure : BlockStructure
        The block structure.
    widths : ndarray (B, r)
        The boxes' half-widths.

    Returns
    -------
    ndarray (B, r)
        Scores for :func:`halve`.
    """
    out = np.stack([np.linalg.norm(N[:, b.col_slice, :], axis=(1, 2)) * np.linalg.norm(N[:, :, b.row_slice], axis=(1, 2))
                    for b in structure.real_blocks], axis=1)
    zero = ~np.any(out > 0, axis=1)
    out[zero] = widths[zero]
    return out
