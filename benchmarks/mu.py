"""Benchmark: μ bounds of ridecontrol.robust.mu.mussv against SLICOT AB13MD, on six test sets.

Two sets use the WPC block structure: eight real scalars (the perturbed hydrodynamic
coefficients) and one 2×2 complex full block (the performance channel),
``blocks = [[-1, 0]] * 8 + [[2, 2]]``:

* ``wpc``: 200 frequencies (0.1 to 100 rad/s) of a seeded random stable 10×10 transfer
  matrix (12 states, lightly to moderately damped modes between 0.2 and 20 rad/s);
* ``random``: 200 seeded random complex 10×10 matrices (standard normal entries).

Four sets exercise the all-complex fast path (:mod:`ridecontrol.robust.mu._upper_complex`):
200 seeded random 4×4 matrices, complex (``complex-*``) and real (``real-*``, where
σ̄ is often double at the optimum), with the HIMAT structure ``[[2,2],[2,2]]``
(``*-2``) and the distillation column's ``[[1,1],[1,1],[2,2]]`` (``*-3``).

Prints per set, side by side from one run: the time of mussv's upper bound and of
AB13MD (wall and CPU seconds, and their ratio), the tightness (largest relative excess
of ours over AB13MD, and our largest relative gain), and the median and smallest
ratio lower/upper of mussv's lower bound with its time. On ``random`` (where the D–G
upper bound, not the lower bound, limits the ratio: ``benchmarks/mu_gap.py``) one more
line gives the median ratio lower/upper with the upper bound tightened by branch and
bound on the real parameters (``ridecontrol.robust.mu.mu_branch_and_bound``, rel_tol 0.01, at most
400 boxes per matrix), how many matrices converged, the median of the tightened upper
bound over the plain D–G one, and the time of the branch and bound alone (it starts
from the mussv result above). BLAS runs single-threaded, as AB13MD does.

Run: ``PYTHONPATH=src .venv/bin/python benchmarks/mu.py [--seed 0] [--count 200]``
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # AB13MD is single-threaded: compare alike

import argparse  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass  # noqa: E402

import numpy as np  # noqa: E402
import slycot  # noqa: E402

from ridecontrol.robust.mu import mu_branch_and_bound, mussv  # noqa: E402

BLOCKS = [[-1, 0]] * 8 + [[2, 2]]


def random_stable_frequency_response(n_states: int, n_out: int, n_in: int, omega: np.ndarray,
                                     seed: int) -> np.ndarray:
    """Frequency response ``C (jωI − A)^{-1} B + D`` of a seeded random stable system.

    Modes: ``n_states/2`` complex pole pairs ``−ζω_k ± jω_k√(1−ζ²)`` with ω_k log-uniform
    in [0.2, 20] rad/s and ζ uniform in [0.05, 0.5], in real block-diagonal form,
    mixed by a random similarity; B, C, D Gaussian (D scaled by 0.3).

    Parameters
    ----------
    n_states : int
        Number of states (even).
    n_out, n_in : int
        Outputs and inputs.
    omega : ndarray
        Frequencies [rad/s].
    seed : int
        Seed of the generator.

    Returns
    -------
    ndarray (len(omega), n_out, n_in)
        Complex frequency response.
    """
    rng = np.random.default_rng(seed)
    pairs = n_states // 2
    wk = np.exp(rng.uniform(np.log(0.2), np.log(20.0), pairs))
    zeta = rng.uniform(0.05, 0.5, pairs)
    A0 = np.zeros((2 * pairs, 2 * pairs))
    for k in range(pairs):
        re, im = -zeta[k] * wk[k], wk[k] * np.sqrt(1 - zeta[k] ** 2)
        A0[2 * k:2 * k + 2, 2 * k:2 * k + 2] = [[re, im], [-im, re]]
    T = rng.standard_normal((2 * pairs, 2 * pairs)) + 3 * np.eye(2 * pairs)
    A = T @ A0 @ np.linalg.inv(T)
    B = rng.standard_normal((2 * pairs, n_in))
    C = rng.standard_normal((n_out, 2 * pairs)) * np.sqrt(wk.repeat(2))[None, :] / 3
    D = 0.3 * rng.standard_normal((n_out, n_in))
    eye = np.eye(2 * pairs)
    return np.stack([C @ np.linalg.solve(1j * w * eye - A, B) + D for w in omega])


def random_matrices(count: int, seed: int) -> np.ndarray:
    """``count`` seeded random complex 10×10 matrices with standard normal parts.

    Parameters
    ----------
    count : int
        Number of matrices.
    seed : int
        Seed of the generator.

    Returns
    -------
    ndarray (count, 10, 10)
        The matrices.
    """
    rng = np.random.default_rng(seed)
    return rng.standard_normal((count, 10, 10)) + 1j * rng.standard_normal((count, 10, 10))


@dataclass(frozen=True)
class Timed:
    """A result with the wall and CPU seconds it took.

    Parameters
    ----------
    value : object
        The result.
    wall : float
        Wall-clock seconds.
    cpu : float
        CPU seconds of this process.
    """

    value: object
    wall: float
    cpu: float


def timed(run: Callable[[], object]) -> Timed:
    """Run ``run()`` and time it.

    Parameters
    ----------
    run : callable
        The work.

    Returns
    -------
    Timed
        Its result and times.
    """
    w0, c0 = time.perf_counter(), time.process_time()
    value = run()
    return Timed(value, time.perf_counter() - w0, time.process_time() - c0)


@dataclass(frozen=True)
class TestSet:
    """A stack of matrices with its block structure, in both tools' conventions.

    Parameters
    ----------
    name : str
        Printed name.
    M : ndarray (F, n, n)
        The matrices.
    blocks : list of list of int
        mussv block structure.
    label : str
        How the structure is printed.
    nblock, itype : ndarray of int
        AB13MD's block sizes and types (1 real, 2 complex).
    """

    name: str
    M: np.ndarray
    blocks: list
    label: str
    nblock: np.ndarray
    itype: np.ndarray


def wpc_set(name: str, M: np.ndarray) -> TestSet:
    """The WPC structure (eight real scalars and a 2×2 complex block) on ``M``."""
    return TestSet(name, M, BLOCKS, "[[-1,0]]*8 + [[2,2]]", np.array([1] * 8 + [2]), np.array([1] * 8 + [2]))


def complex_sets(count: int, seed: int) -> list[TestSet]:
    """All-complex structures (mussv's fast path): the HIMAT and the distillation-column shapes.

    Seeded random 4×4 matrices, complex (standard normal parts) and real (whose σ̄ is
    often double at the optimum, a kink), with blocks ``[[2,2],[2,2]]`` (one free D
    scale) and ``[[1,1],[1,1],[2,2]]`` (two).

    Parameters
    ----------
    count : int
        Matrices per set.
    seed : int
        Seed of the generator.

    Returns
    -------
    list of TestSet
        Four sets.
    """
    rng = np.random.default_rng(seed + 1)
    cplx = rng.standard_normal((count, 4, 4)) + 1j * rng.standard_normal((count, 4, 4))
    real = rng.standard_normal((count, 4, 4)) + 0j
    two = ([[2, 2], [2, 2]], "[[2,2],[2,2]]", np.array([2, 2]), np.array([2, 2]))
    three = ([[1, 1], [1, 1], [2, 2]], "[[1,1],[1,1],[2,2]]", np.array([1, 1, 2]), np.array([2, 2, 2]))
    return [TestSet(f"{kind}-{k}", M, *structure) for k, structure in ((2, two), (3, three))
            for kind, M in (("complex", cplx), ("real", real))]


def ab13md_bounds(ts: TestSet) -> np.ndarray:
    """AB13MD upper bound of each matrix, cold-started.

    (slycot's warm start ``x`` from the previous frequency hung on this problem, so
    every call starts cold.)

    Parameters
    ----------
    ts : TestSet
        The matrices and their structure.

    Returns
    -------
    ndarray (F,)
        The bounds.
    """
    return np.array([slycot.ab13md(Mi, ts.nblock, ts.itype)[0] for Mi in ts.M])


def report(ts: TestSet, branch: bool = False) -> None:
    """Compare mussv and AB13MD on one test set and print the figures.

    Parameters
    ----------
    ts : TestSet
        The matrices and their structure.
    branch : bool
        Also tighten the upper bound by branch and bound and print that line.
    """
    M = ts.M
    n = M.shape[1]
    upper = timed(lambda: mussv(M, ts.blocks, lower=False))
    ab = timed(lambda: ab13md_bounds(ts))
    both = timed(lambda: mussv(M, ts.blocks))
    ratio = upper.value.upper / ab.value
    res = both.value
    low = res.lower / res.upper
    det_resid = np.linalg.svd(np.eye(n) - M @ res.delta, compute_uv=False)[:, -1]
    print(f"[{ts.name}] {M.shape[0]} matrices {n}x{n}, blocks {ts.label}")
    print(f"  upper bound time: mussv {upper.wall:.2f} s wall / {upper.cpu:.2f} s CPU, "
          f"AB13MD {ab.wall:.2f} s wall / {ab.cpu:.2f} s CPU; "
          f"ratio mussv/AB13MD {upper.wall / ab.wall:.2f} (wall), {upper.cpu / ab.cpu:.2f} (CPU)")
    print(f"  tightness: max (mussv/AB13MD - 1) = {ratio.max() - 1:.2e}, "
          f"matrices above 1e-7: {np.sum(ratio > 1 + 1e-7)}; "
          f"min (mussv/AB13MD - 1) = {ratio.min() - 1:.2e}")
    print(f"  lower bound: median lower/upper {np.median(low):.4f}, min {low.min():.4f}, "
          f"found at {np.mean(res.lower > 0):.0%}; max smallest singular value of I - M delta "
          f"{det_resid.max():.1e}; upper+lower {both.wall:.2f} s wall / {both.cpu:.2f} s CPU")
    if branch:
        bnb = timed(lambda: mu_branch_and_bound(M, ts.blocks, rel_tol=0.01, max_boxes=400, base=res))
        b = bnb.value
        print(f"  branch and bound: median lower/upper {np.median(b.lower / b.upper):.4f}, "
              f"min {np.min(b.lower / b.upper):.4f}; converged (upper <= 1.01 lower) "
              f"{int(np.sum(b.converged))} of {M.shape[0]}; median upper / D-G upper "
              f"{np.median(b.upper / b.plain_upper):.4f}; boxes median {np.median(b.boxes):.0f}, "
              f"max {b.boxes.max()}; {bnb.wall:.2f} s wall / {bnb.cpu:.2f} s CPU")


def main() -> None:
    """Run the benchmark on the test sets and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--count", type=int, default=200)
    args = parser.parse_args()
    omega = np.logspace(-1, 2, args.count)
    report(wpc_set("wpc", random_stable_frequency_response(12, 10, 10, omega, args.seed)))
    report(wpc_set("random", random_matrices(args.count, args.seed)), branch=True)
    for ts in complex_sets(args.count, args.seed):
        report(ts)


if __name__ == "__main__":
    main()
