"""Exact discretisation of a linear plant and its fast propagation: the simulator's engine.

A plant ``x' = A x + B v`` (:class:`ridecontrol.vessel.plant.LinearPlant`) is
stepped with its input linear between samples (:func:`first_order_hold`) or held
over each step (:func:`zero_order_hold`), and a whole record is propagated
mode by mode (:func:`propagate_linear`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter

__all__ = ["FirstOrderHold", "first_order_hold", "propagate_linear", "zero_order_hold"]


@dataclass(frozen=True)
class FirstOrderHold:
    """Exact discretisation for inputs linear between samples.

    ``x[k+1] = Φ x[k] + Γ0 v[k] + Γ1 v[k+1]``.

    Parameters
    ----------
    phi, gamma0, gamma1 : ndarray
        Discrete matrices.
    dt : float
        Step [s].
    """

    phi: np.ndarray
    gamma0: np.ndarray
    gamma1: np.ndarray
    dt: float

    def held_constant(self) -> "FirstOrderHold":
        """The same system with its input held constant over each step: ``x[k+1] = Φ x[k] + Γ v[k]``.

        Returns
        -------
        FirstOrderHold
            ``gamma0 = Γ``, ``gamma1 = 0``.
        """
        # An input held constant is the linear-between-samples case with equal end values: Γ = Γ0 + Γ1.
        gamma = self.gamma0 + self.gamma1
        return FirstOrderHold(phi=self.phi, gamma0=gamma, gamma1=np.zeros_like(gamma), dt=self.dt)


def first_order_hold(a: np.ndarray, b: np.ndarray, dt: float) -> FirstOrderHold:
    """Discretise ``x' = A x + B v`` exactly for v linear between samples.

    Uses the block exponential of ``[[A, B, 0], [0, 0, I/dt], [0, 0, 0]]·dt``
    (Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, §6.3).

    Parameters
    ----------
    a : ndarray, shape (n, n)
        State matrix.
    b : ndarray, shape (n, m)
        Input matrix.
    dt : float
        Step [s].

    Returns
    -------
    FirstOrderHold
        The discrete matrices.
    """
    n, m = b.shape
    block = np.zeros((n + 2 * m, n + 2 * m))
    block[:n, :n] = a * dt
    block[:n, n:n + m] = b * dt
    block[n:n + m, n + m:] = np.eye(m)
    e = expm(block)
    phi = e[:n, :n]
    g1 = e[:n, n:n + m]
    g2 = e[:n, n + m:]
    return FirstOrderHold(phi=phi, gamma0=g1 - g2, gamma1=g2, dt=dt)


def zero_order_hold(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Φ and Γ of :meth:`FirstOrderHold.held_constant`: ``x[k+1] = Φ x[k] + Γ v[k]`` for v held over each step.

    Parameters
    ----------
    a : ndarray, shape (n, n)
        State matrix of ``x' = A x + B v``.
    b : ndarray, shape (n, m)
        Its input matrix.
    dt : float
        Hold interval [s].

    Returns
    -------
    phi, gamma : ndarray
        The discrete matrices.
    """
    hold = first_order_hold(a, b, dt).held_constant()
    return hold.phi, hold.gamma0


def propagate_linear(hold: FirstOrderHold, inputs: np.ndarray, x0: np.ndarray,
                     output: np.ndarray | None = None) -> np.ndarray:
    """States (or outputs) of a linear system driven by sampled inputs, at C speed.

    The recursion is diagonalised (Φ = V Λ V⁻¹) and each mode filtered with
    :func:`scipy.signal.lfilter`, which is exact up to rounding for a
    diagonalisable Φ (true for the damped heave/pitch model). Of a conjugate
    pair of modes only one is filtered (the input is real, so the other is its
    conjugate).

    Parameters
    ----------
    hold : FirstOrderHold
        Discretisation.
    inputs : ndarray, shape (m_samples, n_inputs)
        Input samples v[k].
    x0 : ndarray, shape (n,)
        Initial state.
    output : ndarray, shape (p, n), optional
        Return ``x[k] @ output.T`` instead of the states (cheaper for large n).

    Returns
    -------
    ndarray, shape (m_samples, n) or (m_samples, p)
        States x[k] (or outputs).
    """
    lam, vecs = np.linalg.eig(hold.phi)
    vinv = np.linalg.inv(vecs)
    keep = np.flatnonzero(lam.imag >= 0)
    weight = np.where(np.abs(lam[keep].imag) > 0, 2.0, 1.0)
    c_out = vecs if output is None else np.asarray(output, dtype=float) @ vecs
    c_keep = c_out[:, keep] * weight
    # One row per kept mode (contiguous for lfilter); the products are BLAS matrix products.
    inputs_t = np.ascontiguousarray(np.asarray(inputs, dtype=float).T)
    modal_drive = (vinv[keep] @ hold.gamma0) @ inputs_t[:, :-1] + (vinv[keep] @ hold.gamma1) @ inputs_t[:, 1:]
    n_samples = inputs.shape[0]
    z = np.empty((len(keep), n_samples), dtype=complex)
    z[:, 0] = (vinv @ x0)[keep]
    for i, li in enumerate(lam[keep]):
        # z[k] = λ z[k-1] + d[k-1]; lfilter's zi carries z[0] in.
        z[i, 1:], _ = lfilter([1.0], [1.0, -li], modal_drive[i], zi=[li * z[i, 0]])
    return (c_keep @ z).real.T
