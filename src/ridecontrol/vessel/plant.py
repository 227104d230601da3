"""Linear vessel dynamics for time-domain simulation.

The simulator only needs ``x' = A x + B_w F + B_u u`` with motions read off the
state. :class:`LinearPlant` is that interface, with two instances:

* ``constant`` — the constant-coefficient model of paper eq. 5
  (:meth:`LinearPlant.from_coefficients`);
* ``memory`` — Cummins' equation with the fitted fluid-memory radiation system
  (:meth:`LinearPlant.fluid_memory`, docs/fluid-memory.md): the first four
  states stay ``[ξ3', ξ5', ξ3, ξ5]``, the radiation states follow.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter

from ..model.dofs import MOTIONS, STATE_NAMES
from ..model.coefficients import HeavePitchCoefficients, state_space_matrices
from ..vessel.radiation import RadiationModel

__all__ = ["MEASURED_STATES", "PLANT_KINDS", "FirstOrderHold", "LinearPlant", "first_order_hold", "propagate_linear",
           "zero_order_hold"]

PLANT_KINDS: tuple[str, ...] = ("memory", "constant")
"""Names of the time-domain plants: fluid-memory (default) and paper eq. 5."""

MEASURED_STATES: tuple[int, ...] = tuple(STATE_NAMES.index(name) for name in MOTIONS)
"""Indices of the measured motions (heave, pitch) among the states (and the first outputs of
:meth:`LinearPlant.motion_output`)."""


@dataclass(frozen=True)
class LinearPlant:
    """Linear heave/pitch dynamics ``x' = A x + B_w F + B_u u``.

    Parameters
    ----------
    a : ndarray, shape (n, n)
        State matrix; states 0..3 are ``[ξ3', ξ5', ξ3, ξ5]``.
    b_wave : ndarray, shape (n, 2)
        Input matrix of the wave force and moment ``[F3, F5]``.
    b_control : ndarray, shape (n, 2)
        Input matrix of the control force and moment ``[F_u, M_u]``.
    dofs : tuple of str
        Names of the degrees of freedom whose velocities and displacements are the first states
        (default :data:`ridecontrol.model.dofs.MOTIONS`, ``("heave", "pitch")``).
    """

    a: np.ndarray
    b_wave: np.ndarray
    b_control: np.ndarray
    dofs: tuple[str, ...] = MOTIONS

    @classmethod
    def from_coefficients(cls, coeffs: HeavePitchCoefficients) -> "LinearPlant":
        """The constant-coefficient model of paper eq. 5 (:func:`ridecontrol.model.statespace.state_space_matrices`).

        Parameters
        ----------
        coeffs : HeavePitchCoefficients
            Added mass, damping and stiffness frozen at one encounter frequency.

        Returns
        -------
        LinearPlant
            The plant.
        """
        a, bw, bu = state_space_matrices(coeffs)
        return cls(a=a, b_wave=bw, b_control=bu, dofs=coeffs.dofs)

    @classmethod
    def fluid_memory(cls, mass_matrix: np.ndarray, stiffness: np.ndarray, radiation: RadiationModel,
                     extra_damping: np.ndarray | None = None) -> "LinearPlant":
        """Cummins' equation ``(M + A∞) ξ̈ + (B∞ + B_e) ξ̇ + (C + C∞) ξ + μ = F + u``, ``μ = K(s) ξ̇``.

        Parameters
        ----------
        mass_matrix : ndarray, shape (2, 2)
            Rigid-body inertia.
        stiffness : ndarray, shape (2, 2)
            Restoring matrix (hydrostatics plus any appendage term).
        radiation : RadiationModel
            The fitted radiation system (A∞, constant damping and stiffness, memory part).
        extra_damping : ndarray, shape (2, 2), optional
            Damping outside the radiation data (e.g. the fixed foils).

        Returns
        -------
        LinearPlant
            States ``[ξ3', ξ5', ξ3, ξ5, x_r...]``.
        """
        ar, br, cr = radiation.memory_statespace()
        n = 4 + ar.shape[0]
        inv = np.linalg.inv(mass_matrix + radiation.added_mass_inf)
        damping = radiation.damping_inf + (0.0 if extra_damping is None else extra_damping)
        a = np.zeros((n, n))
        a[:2, :2] = -inv @ damping
        a[:2, 2:4] = -inv @ (stiffness + radiation.stiffness)
        a[:2, 4:] = -inv @ cr
        a[2:4, :2] = np.eye(2)
        a[4:, 4:] = ar
        a[4:, :2] = br
        b = np.zeros((n, 2))
        b[:2] = inv
        return cls(a=a, b_wave=b, b_control=b.copy())

    def damping_ratios(self) -> tuple[np.ndarray, np.ndarray]:
        """Natural frequencies and damping ratios of the plant's modes.

        Returns
        -------
        frequencies : ndarray
            |λ| of each oscillatory mode (Im λ > 0) [rad/s], ascending.
        ratios : ndarray
            ζ = −Re λ / |λ| of each.
        """
        lam = np.linalg.eigvals(self.a)
        lam = lam[lam.imag > 1e-9]
        lam = lam[np.argsort(np.abs(lam))]
        return np.abs(lam), -lam.real / np.abs(lam)

    @property
    def n_states(self) -> int:
        """Number of states."""
        return self.a.shape[0]

    def is_stable(self) -> bool:
        """Whether every eigenvalue of A has a negative real part."""
        return bool(np.all(np.linalg.eigvals(self.a).real < 0))

    def measurement_output(self) -> np.ndarray:
        """Output matrix of the measured motions ``[ξ3, ξ5]`` (the controllers' inputs).

        Returns
        -------
        ndarray, shape (2, n)
            Rows of the identity at :data:`MEASURED_STATES`.
        """
        return np.eye(self.n_states)[list(MEASURED_STATES)]

    def motion_output(self) -> np.ndarray:
        """Output matrix of ``[ξ3', ξ5', ξ3, ξ5]`` and the state part of the accelerations ``A[:2] x``.

        Returns
        -------
        ndarray, shape (6, n)
            Rows: the four motion states, then ``A[:2]`` (so that the accelerations are
            ``y[:, 4:] + F B_w[:2]ᵀ + u B_u[:2]ᵀ``).
        """
        return np.vstack([np.eye(self.n_states)[:4], self.a[:2]])

    def accelerations_from_output(self, outputs: np.ndarray, wave: np.ndarray,
                                  control: np.ndarray | None = None) -> np.ndarray:
        """Heave and pitch accelerations from :meth:`motion_output` samples and the inputs.

        Parameters
        ----------
        outputs : ndarray, shape (m, 6)
            Samples of ``motion_output() @ x``.
        wave : ndarray, shape (m, 2)
            Wave force samples.
        control : ndarray, shape (m, 2), optional
            Control force samples.

        Returns
        -------
        ndarray, shape (m, 2)
            ``[ξ3'', ξ5'']``.
        """
        acc = outputs[:, 4:6] + _rows_times(wave, self.b_wave[:2])
        if control is not None:
            acc = acc + _rows_times(control, self.b_control[:2])
        return acc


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


def _rows_times(rows: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``rows @ matrix.T`` for a tall, skinny ``rows``.

    einsum avoids BLAS here: for (10⁵..10⁶ × 4) by (4 × 4) products threaded
    BLAS is slower than a plain loop, markedly so on a loaded machine.
    """
    return np.einsum("nj,kj->nk", rows, matrix)
