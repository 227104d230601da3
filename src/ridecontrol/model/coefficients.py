"""Constant-coefficient heave/pitch model (paper eq. 2, 4, 5): coefficients, matrices, responses.

State ``x = [ξ3', ξ5', ξ3, ξ5]``, wave input ``F = [F3, F5]``, control input
``u = [F_u, M_u]``. Matrix layout follows ``docs/conventions.md``. Only numpy:
the python-control form is :func:`ridecontrol.model.statespace.vessel_statespace`,
so that loading a vessel does not load python-control (and, through it, matplotlib).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .dofs import MOTIONS

__all__ = ["HeavePitchCoefficients", "coupled_natural_frequencies", "frequency_response", "motion_impedance",
           "state_space_matrices"]


@dataclass(frozen=True)
class HeavePitchCoefficients:
    """Coefficients of the coupled equations of motion at one encounter frequency (heave/pitch by default).

    Every matrix is n×n, n = ``len(dofs)``, indexed ``[k, j]`` = force in dof k due to
    motion of dof j, in the order of ``dofs``; another set of degrees of freedom (roll
    next) is other data, not another container.

    Parameters
    ----------
    mass_matrix : ndarray
        Rigid-body inertia ``diag(M, I55)`` [kg, kg m^2].
    added_mass : ndarray
        Added mass A_kj [kg, kg m, kg m^2].
    damping : ndarray
        Radiation (plus any viscous) damping B_kj [N s/m, N s, N m s].
    stiffness : ndarray
        Restoring coefficients C_kj [N/m, N, N m].
    encounter_omega : float
        Encounter frequency at which A and B were taken [rad/s].
    speed : float
        Forward speed [m/s].
    dofs : tuple of str
        Names of the degrees of freedom, the order of the matrices' rows and columns
        (default :data:`ridecontrol.model.dofs.MOTIONS`, ``("heave", "pitch")``).
    """

    mass_matrix: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    encounter_omega: float
    speed: float
    dofs: tuple[str, ...] = MOTIONS

    def __post_init__(self) -> None:
        dofs = tuple(self.dofs)
        if not dofs or len(set(dofs)) != len(dofs):
            raise ValueError(f"dofs: expected distinct names, got {dofs!r}")
        object.__setattr__(self, "dofs", dofs)
        n = len(dofs)
        for name in ("mass_matrix", "added_mass", "damping", "stiffness"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (n, n):
                raise ValueError(f"{name}: expected a {n}x{n} matrix (dofs {dofs}), got shape {value.shape}")
            object.__setattr__(self, name, value)

    @property
    def total_inertia(self) -> np.ndarray:
        """A1 = M + A (paper eq. 5 with its typo corrected)."""
        return self.mass_matrix + self.added_mass

    def perturbed(self, added_mass_scale: np.ndarray | None = None,
                  damping_scale: np.ndarray | None = None) -> "HeavePitchCoefficients":
        """Return a copy with A_kj and B_kj multiplied element-wise by the given factors.

        Parameters
        ----------
        added_mass_scale, damping_scale : ndarray, optional
            2×2 factors ``(1 + p_kj δ_kj)``; ``None`` leaves the matrix unchanged.

        Returns
        -------
        HeavePitchCoefficients
            The perturbed coefficients.
        """
        a = self.added_mass if added_mass_scale is None else self.added_mass * np.asarray(added_mass_scale)
        b = self.damping if damping_scale is None else self.damping * np.asarray(damping_scale)
        return replace(self, added_mass=a, damping=b)


def state_space_matrices(coeffs: HeavePitchCoefficients) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """State matrix and input matrices of paper eq. 5.

    Parameters
    ----------
    coeffs : HeavePitchCoefficients
        Coefficients frozen at one encounter frequency (M, A, B, C).

    Returns
    -------
    A : ndarray, shape (2n, 2n)
        ``[[-A1⁻¹B1, -A1⁻¹C1], [I, 0]]`` for the n = ``len(coeffs.dofs)`` velocities then displacements.
    B_wave : ndarray, shape (2n, n)
        Input matrix of the wave force (``[F3, F5]`` for heave/pitch): ``[[A1⁻¹], [0]]``.
    B_control : ndarray, shape (2n, n)
        Input matrix of the control force (``[F_u, M_u]``; equal to ``B_wave``).
    """
    n = len(coeffs.dofs)
    a1_inv = np.linalg.inv(coeffs.total_inertia)
    a = np.zeros((2 * n, 2 * n))
    a[:n, :n] = -a1_inv @ coeffs.damping
    a[:n, n:] = -a1_inv @ coeffs.stiffness
    a[n:, :n] = np.eye(n)
    b = np.zeros((2 * n, n))
    b[:n, :] = a1_inv
    return a, b, b.copy()



def frequency_response(coeffs: HeavePitchCoefficients, encounter_omega: np.ndarray) -> np.ndarray:
    """Complex response of (heave, pitch) to a unit force (F3, F5) of the constant model.

    Uses Capytaine's ``e^{-iωt}`` convention: ``H = [−ω²A1 − iωB1 + C1]⁻¹``.

    Parameters
    ----------
    coeffs : HeavePitchCoefficients
        Constant coefficients.
    encounter_omega : array_like
        Encounter frequencies [rad/s], shape (n,).

    Returns
    -------
    ndarray, shape (n, 2, 2)
        ``H[i, k, j]``: motion of dof k per unit force in dof j at frequency i.
    """
    w = np.atleast_1d(np.asarray(encounter_omega, dtype=float))
    return np.linalg.inv(motion_impedance(w, coeffs.total_inertia, coeffs.damping, coeffs.stiffness))


def motion_impedance(encounter_omega: np.ndarray, total_inertia: np.ndarray, damping: np.ndarray,
                     stiffness: np.ndarray) -> np.ndarray:
    """``Z(ω_e) = −ω_e² (M + A) − iω_e B + C`` (Capytaine's e^{−iωt} convention), so that ``Z X = F``.

    Parameters
    ----------
    encounter_omega : ndarray, shape (n,)
        Encounter frequencies [rad/s].
    total_inertia, damping : ndarray, shape (2, 2) or (n, 2, 2)
        M + A and B, constant or one matrix per frequency.
    stiffness : ndarray, shape (2, 2)
        C.

    Returns
    -------
    ndarray, shape (n, 2, 2)
        The impedance at each frequency.
    """
    w = np.asarray(encounter_omega, dtype=float)[:, None, None]
    return -(w**2) * total_inertia - 1j * w * damping + stiffness


def coupled_natural_frequencies(coeffs: HeavePitchCoefficients) -> np.ndarray:
    """Undamped natural frequencies of the coupled heave/pitch system [rad/s].

    Parameters
    ----------
    coeffs : HeavePitchCoefficients
        Constant coefficients.

    Returns
    -------
    ndarray, shape (2,)
        Ascending natural frequencies from ``det(C − ω² A1) = 0``.
    """
    eig = np.linalg.eigvals(np.linalg.solve(coeffs.total_inertia, coeffs.stiffness))
    return np.sort(np.sqrt(np.abs(eig.real)))
