"""Seeded random state-space systems for the tests (``control.rss`` ignores numpy seeds)."""

from __future__ import annotations

import control
import numpy as np


def stable_system(rng: np.random.Generator, n: int, p: int, m: int, *, feedthrough: float = 0.0,
                  inputs: list[str] | None = None, outputs: list[str] | None = None) -> control.StateSpace:
    """A random asymptotically stable system drawn from ``rng``.

    The state matrix is a normal random matrix shifted left so that its rightmost
    eigenvalue has real part in [−1, −0.1].

    Parameters
    ----------
    rng : numpy.random.Generator
        Source of all draws (the tests' ``rng`` fixture).
    n, p, m : int
        States, outputs and inputs (``n = 0``: a static gain).
    feedthrough : float
        Standard deviation of the entries of ``D`` (0: strictly proper).
    inputs, outputs : list of str, optional
        Signal names.

    Returns
    -------
    control.StateSpace
        The system.
    """
    a = rng.normal(size=(n, n))
    if n:
        a -= (np.linalg.eigvals(a).real.max() + rng.uniform(0.1, 1.0)) * np.eye(n)
    b, c = rng.normal(size=(n, m)), rng.normal(size=(p, n))
    d = feedthrough * rng.normal(size=(p, m))
    return control.ss(a, b, c, d, inputs=inputs, outputs=outputs)
