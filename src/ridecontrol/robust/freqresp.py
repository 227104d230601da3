"""The fast path: vectorised frequency response of a state-space system on a grid.

μ analysis and D–K iteration evaluate closed loops of 20–100 states at hundreds
of frequencies, many times per design. python-control's
:meth:`control.StateSpace.frequency_response` loops over the frequencies in
Python; this reduces ``A`` to Hessenberg form once and solves all frequencies in
one batched call. ``benchmarks/freqresp.py`` measures both on the design grid
(docs/mu-synthesis.md, "Fast path"); everything else uses python-control.
"""

from __future__ import annotations

import control
import numpy as np
from scipy.linalg import hessenberg

__all__ = ["freqresp"]


def freqresp(sys: control.StateSpace, omega: np.ndarray) -> np.ndarray:
    """Complex frequency response ``C (jωI − A)⁻¹ B + D`` on a grid.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system with ``p`` outputs and ``m`` inputs.
    omega : array_like, shape (k,)
        Frequencies, rad/s.

    Returns
    -------
    numpy.ndarray, shape (k, p, m)
        Response at each frequency (frequency first, as μ on a grid wants it).
    """
    w = np.asarray(omega, dtype=float).ravel()
    A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    p, m = D.shape
    n = A.shape[0]
    if n == 0:
        return np.broadcast_to(D.astype(complex), (w.size, p, m)).copy()
    # Reduce A to Hessenberg form once: each solve then stays well conditioned and cheap.
    H, Q = hessenberg(A, calc_q=True)
    Bq, Cq = Q.T @ B, C @ Q
    eye = np.eye(n)
    lhs = 1j * w[:, None, None] * eye[None] - H[None]
    X = np.linalg.solve(lhs, np.broadcast_to(Bq.astype(complex), (w.size, n, m)))
    return Cq[None] @ X + D[None]
