"""Benchmark: where the gap between mussv's bounds lies, on random mixed matrices.

On seeded random complex 10×10 matrices with the WPC structure (eight real scalars and
one 2×2 complex full block, ``blocks = [[-1, 0]] * 8 + [[2, 2]]``, the ``random`` set
of ``benchmarks/mu.py``), the median ratio lower/upper of mussv is about 0.92. This
script asks which bound is loose: for each matrix it tries to *prove* μ < (1 + tol)·lower
by branch and bound on the real parameters.

At a level β, the real parameters range over [−1/β, 1/β]. A sub-box with centre c and
half-widths w (in units of 1/β) is, after the loop transformation
``I − M(C + W δ) = (I − M C)(I − N δ)``, the μ problem of

    N = (I − M C)^{-1} M W,   C = diag(c/β, 0),   W = diag(w/β, I/β),

with δ real in [−1, 1] and the complex block in the unit ball: the box holds a
destabilising Δ of size ≤ 1/β only if μ(N) ≥ 1. A box whose D–G upper bound of N is
below 1 is cleared; a box with a lower bound ≥ 1 proves μ ≥ β; the others are halved
along their widest parameter. When every box is cleared, μ(M) < β is proved, so
lower ≤ μ < (1 + tol)·lower: the lower bound is within ``tol`` of μ and the rest of
the gap is the D–G upper bound's own conservatism.

Prints per matrix: mussv's upper and lower bound, their ratio, the outcome of the proof
and the boxes it took; then the medians. The recentring and halving are those of
``ridecontrol.robust.mu.mu_branch_and_bound`` (boxes halved along the widest parameter here), whose
``mu_branch_and_bound`` turns this proof into a tightened upper bound
(``benchmarks/mu.py`` prints it).

Run: ``PYTHONPATH=src .venv/bin/python benchmarks/mu_gap.py [--count 20] [--tol 0.01]``
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # small problems: one BLAS thread is faster

import argparse  # noqa: E402

import numpy as np  # noqa: E402

from mu import random_matrices  # noqa: E402  (benchmarks/mu.py beside this script: the same random set)
from ridecontrol.robust.mu import mussv, parse_blocks  # noqa: E402
from ridecontrol.robust.mu._branch import box_matrices, halve  # noqa: E402

BLOCKS = [[-1, 0]] * 8 + [[2, 2]]
STRUCTURE = parse_blocks(BLOCKS)
N_REAL = 8


def prove_below(M: np.ndarray, beta: float, max_boxes: int) -> tuple[str, int]:
    """Branch and bound on the real parameters: is μ(M) < β?

    Parameters
    ----------
    M : ndarray (10, 10)
        The matrix.
    beta : float
        The level to prove μ below.
    max_boxes : int
        Give up when this many boxes are open at once.

    Returns
    -------
    outcome, boxes
        ``"mu < beta"`` (every box cleared), ``"mu >= beta"`` (a box's lower bound
        reached 1) or ``"undecided"``; and the number of boxes analysed.
    """
    centres, widths = np.zeros((1, N_REAL)), np.ones((1, N_REAL))
    used = 0
    while centres.shape[0]:
        if centres.shape[0] > max_boxes:
            return "undecided", used
        N, ok = box_matrices(M, STRUCTURE, beta, centres, widths)
        res = mussv(N, BLOCKS)
        used += centres.shape[0]
        if np.any(res.lower[ok] >= 1.0):
            return "mu >= beta", used
        open_ = (res.upper >= 1.0) | ~ok      # a box with a near-singular I − MC is split
        centres, widths = halve(centres[open_], widths[open_])
    return "mu < beta", used


def main() -> None:
    """Run the proof on each matrix and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--tol", type=float, default=0.01, help="prove mu < (1 + tol) lower")
    parser.add_argument("--max-boxes", type=int, default=2000)
    args = parser.parse_args()
    M = random_matrices(args.count, args.seed)
    res = mussv(M, BLOCKS)
    proved = []
    print(f"{args.count} random 10x10 matrices, blocks [[-1,0]]*8 + [[2,2]]; "
          f"proof of mu < (1 + {args.tol:g}) lower by branch and bound on the real parameters")
    print(" k    upper    lower  lower/upper  outcome      boxes")
    for k in range(args.count):
        lo, up = float(res.lower[k]), float(res.upper[k])
        outcome, used = prove_below(M[k], (1.0 + args.tol) * lo, args.max_boxes)
        proved.append(outcome == "mu < beta")
        print(f"{k:2d} {up:8.4f} {lo:8.4f}  {lo / up:11.4f}  {outcome:11s} {used:6d}", flush=True)
    ratio = res.lower / res.upper
    mu_hi = np.where(proved, (1.0 + args.tol) * res.lower, res.upper)
    print(f"median lower/upper {np.median(ratio):.4f}; proved mu < (1 + {args.tol:g}) lower on "
          f"{sum(proved)} of {args.count}; there median lower/upper {np.median(ratio[proved]):.4f}, "
          f"median D-G upper / proved bound on mu {np.median((res.upper / mu_hi)[proved]):.4f}")


if __name__ == "__main__":
    main()
