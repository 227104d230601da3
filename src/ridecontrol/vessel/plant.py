"""The vessel's linear heave/pitch dynamics, the plant of time-domain simulation.

The simulator only needs ``x' = A x + B_w F + B_u u`` with motions read off the
state. :class:`LinearPlant` is that interface, with two instances:

* ``constant`` — the constant-coefficient model of paper eq. 5
  (:meth:`LinearPlant.from_coefficients`);
* ``memory`` — Cummins' equation with the fitted fluid-memory radiation system
  (:meth:`LinearPlant.fluid_memory`, docs/fluid-memory.md): the first four
  states stay ``[ξ3', ξ5', ξ3, ξ5]``, the radiation states follow.

:class:`ridecontrol.vessel.vessel.VesselAtSpeed` builds both for its speed
(``memory_plant``, ``constant_plant``); the discretisation that steps a plant in
time is the simulator's (:mod:`ridecontrol.simulation.discretisation`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.dofs import MOTIONS, STATE_NAMES
from ..model.coefficients import HeavePitchCoefficients, state_space_matrices
from .radiation import RadiationModel

__all__ = ["MEASURED_STATES", "PLANT_KINDS", "LinearPlant"]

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


def _rows_times(rows: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``rows @ matrix.T`` for a tall, skinny ``rows``.

    einsum avoids BLAS here: for (10⁵..10⁶ × 4) by (4 × 4) products threaded
    BLAS is slower than a plain loop, markedly so on a loaded machine.
    """
    return np.einsum("nj,kj->nk", rows, matrix)
