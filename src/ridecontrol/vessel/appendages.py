"""Lift of the fixed T-foils from their relative inflow: the "actuator" part of the coefficients.

Paper §2: the total coefficients are the potential-flow part plus the parts
"produced by the viscosity and actuators". A T-foil held at a fixed angle
relative to the hull sees its angle of attack change with

* its own vertical velocity w_f = ξ3' − x_T ξ5' (the flow comes up at it at −w_f),
* the hull's pitch ξ5 (bow down turns the foil nose down: α changes by −ξ5),
* the incident wave's orbital vertical velocity at the foil, w_0 (deep water,
  head seas, per unit amplitude at the origin: w_0 = −iω e^{k z_T} e^{−i k x_T},
  k = ω²/g, Capytaine's e^{−iωt}; ω the wave frequency, seen at the encounter frequency),

so its lift changes by ΔL = n ½ρ A C_Lα U² [(w_0 − w_f)/U − ξ5] = b (w_0 − w_f) − b U ξ5
with b = n ½ρ A C_Lα U. With the lift at x_T (moment −x_T ΔL) this is

* a damper:  B33 += b,  B35 += −x_T b,  B53 += −x_T b,  B55 += x_T² b,
* a pitch stiffness: C35 += b U, C55 += −x_T b U (a lifting surface ahead of the CG destabilises pitch),
* a wave force per unit amplitude: F3 += b w_0, F5 += −x_T b w_0.

The trim tabs are left out: a transom flap's lift is set by its deflection in
the flow leaving the transom (Savitsky & Brown), with no comparable
angle-of-attack term, and it sits at the free surface, where the orbital
velocity is part of the hull's own (Froude–Krylov and diffraction) excitation.
"""

from __future__ import annotations

import numpy as np

from ..actuators.actuator_set import ActuatorSet
from ..model.particulars import ActuatorLayout

__all__ = ["actuator_group_dampers", "damper_excitation", "damper_matrices",
           "foil_damping_matrix", "foil_group_dampers", "foil_heave_damping", "foil_stiffness_matrix",
           "foil_wave_excitation", "passive_foil_excitation", "passive_foil_matrices"]


def foil_heave_damping(speed: float, count: int, area: float, lift_slope: float, rho: float) -> float:
    """Damping constant b = n ½ ρ A C_Lα U of fixed foils [N s/m].

    Parameters
    ----------
    speed : float
        Forward speed U [m/s].
    count : int
        Number of foils.
    area : float
        Planform area of one foil [m²].
    lift_slope : float
        Finite-span lift-curve slope C_Lα [1/rad].
    rho : float
        Water density [kg/m³].

    Returns
    -------
    float
        b [N s/m].
    """
    return count * 0.5 * rho * area * lift_slope * speed


def foil_damping_matrix(b: float, x_foil: float) -> np.ndarray:
    """Heave/pitch damping matrix of a vertical damper b at longitudinal position x.

    Parameters
    ----------
    b : float
        Damping constant [N s/m].
    x_foil : float
        Position of the foil's centre of lift [m], positive forward.

    Returns
    -------
    ndarray, shape (2, 2)
        ``[[b, −x b], [−x b, x² b]]`` indexed [influenced, radiating] (heave, pitch).
    """
    return np.array([[b, -x_foil * b], [-x_foil * b, x_foil**2 * b]])


def foil_stiffness_matrix(b: float, speed: float, x_foil: float) -> np.ndarray:
    """Restoring matrix of the foils' lift from the pitch angle (α changes by −ξ5).

    Parameters
    ----------
    b : float
        Damping constant of :func:`foil_heave_damping` [N s/m].
    speed : float
        Forward speed U [m/s].
    x_foil : float
        Position of the foil's centre of lift [m].

    Returns
    -------
    ndarray, shape (2, 2)
        ``[[0, b U], [0, −x b U]]`` (force = −C ξ).
    """
    return np.array([[0.0, b * speed], [0.0, -x_foil * b * speed]])


def foil_wave_excitation(omega: np.ndarray, b: float, x_foil: float, z_foil: float, g: float) -> np.ndarray:
    """Lift of fixed foils from the incident wave's orbital velocity, per unit wave amplitude.

    Parameters
    ----------
    omega : ndarray
        Wave frequencies [rad/s].
    b : float
        Damping constant of :func:`foil_heave_damping` [N s/m].
    x_foil, z_foil : float
        Position of the foils' centre of lift [m] (z < 0 below the waterline).
    g : float
        Gravity [m/s²].

    Returns
    -------
    ndarray, complex, shape (n, 2)
        ``[F3, F5]`` (Capytaine's e^{−iωt}; head seas, elevation of unit amplitude at the origin).
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    k = w**2 / g
    orbital = -1j * w * np.exp(k * z_foil) * np.exp(-1j * k * x_foil)
    force = b * orbital
    return np.stack([force, -x_foil * force], axis=1)


def foil_group_dampers(speed: float, layout: ActuatorLayout, rho: float) -> tuple[tuple[float, float, float], ...]:
    """``(b, x, z)`` of each group of T-foils held still: b = n ½ρ A C_Lα U of the group's n foils (empty at rest).

    The groups of a layout are identical foils (:attr:`ActuatorLayout.tfoil_groups`),
    so each group's b is its count's share of the same lift slope and area (of the
    default actuator models, :meth:`ridecontrol.actuators.actuator_set.ActuatorSet.default`).

    Parameters
    ----------
    speed : float
        Forward speed U [m/s].
    layout : ActuatorLayout
        The foils and their groups.
    rho : float
        Water density [kg/m³].

    Returns
    -------
    tuple of (float, float, float)
        b [N s/m] and the group's x, z [m]; empty at rest.
    """
    if speed <= 0.0:
        return ()
    return actuator_group_dampers(ActuatorSet.default(speed=speed, layout=layout, rho=rho), layout)


def actuator_group_dampers(actuators: ActuatorSet, layout: ActuatorLayout) -> tuple[tuple[float, float, float], ...]:
    """``(b, x, z)`` of each group of T-foils of an actuator set held still (:func:`foil_group_dampers`).

    Parameters
    ----------
    actuators : ActuatorSet
        The foils at their speed and water density (e.g. a vessel-at-speed's, built once).
    layout : ActuatorLayout
        The foils' groups (the layout ``actuators`` was built from).

    Returns
    -------
    tuple of (float, float, float)
        b [N s/m] and the group's x, z [m].
    """
    slope = actuators.tfoil.lift.slope(0.0)
    return tuple((foil_heave_damping(actuators.speed, n, actuators.tfoil.area, slope, actuators.rho), x, z)
                 for n, x, z in layout.tfoil_groups)


def _group_sum(terms: list[np.ndarray], shape: tuple[int, ...], dtype: type = float) -> np.ndarray:
    """Sum of the groups' terms, the first one itself for one group (zeros for none)."""
    if not terms:
        return np.zeros(shape, dtype=dtype)
    total = terms[0]
    for term in terms[1:]:
        total = total + term
    return total


def passive_foil_matrices(speed: float, layout: ActuatorLayout, rho: float) -> tuple[np.ndarray, np.ndarray]:
    """Damping and restoring matrices of the default T-foils held still (zero at rest), summed over the groups.

    Both come from each group's heave damping b (the foils' lift slope at their
    speed): damping from the heave and pitch velocities, restoring from the lift
    of the pitch angle, which grows as b U.

    Parameters
    ----------
    speed : float
        Forward speed U [m/s].
    layout : ActuatorLayout
        Where the foils sit.
    rho : float
        Water density [kg/m³].

    Returns
    -------
    tuple of (ndarray, ndarray), each shape (2, 2)
        B_kj [N s/m, N s, N m s] (:func:`foil_damping_matrix` of each group) and
        C_kj [N/m, N, N m] (:func:`foil_stiffness_matrix` of each group).
    """
    return damper_matrices(foil_group_dampers(speed, layout, rho), speed)


def damper_matrices(dampers: tuple[tuple[float, float, float], ...], speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Damping and restoring matrices of groups of foils held still, from their ``(b, x, z)``.

    Parameters
    ----------
    dampers : tuple of (float, float, float)
        :func:`foil_group_dampers` (or :func:`actuator_group_dampers`) of the foils.
    speed : float
        Forward speed U [m/s] of the dampers.

    Returns
    -------
    tuple of (ndarray, ndarray), each shape (2, 2)
        B_kj and C_kj as in :func:`passive_foil_matrices`.
    """
    lifting = [(b, x) for b, x, _ in dampers if b]
    return (_group_sum([foil_damping_matrix(b, x) for b, x in lifting], (2, 2)),
            _group_sum([foil_stiffness_matrix(b, speed, x) for b, x in lifting], (2, 2)))


def passive_foil_excitation(omega: np.ndarray, speed: float, layout: ActuatorLayout, rho: float,
                            g: float) -> np.ndarray:
    """Lift of the fixed T-foils from the incident wave, per unit amplitude, summed over the groups.

    Parameters
    ----------
    omega : array_like
        Wave frequencies [rad/s].
    speed : float
        Forward speed U [m/s].
    layout : ActuatorLayout
        Where the foils sit (each group at its own x and depth z).
    rho : float
        Water density [kg/m³].
    g : float
        Gravity [m/s²].

    Returns
    -------
    ndarray, complex, shape (n, 2)
        ``[F3, F5]`` (:func:`foil_wave_excitation` of each group).
    """
    return damper_excitation(omega, foil_group_dampers(speed, layout, rho), g)


def damper_excitation(omega: np.ndarray, dampers: tuple[tuple[float, float, float], ...], g: float) -> np.ndarray:
    """Lift of groups of foils held still from the incident wave, per unit amplitude, from their ``(b, x, z)``.

    Parameters
    ----------
    omega : array_like
        Wave frequencies [rad/s].
    dampers : tuple of (float, float, float)
        :func:`foil_group_dampers` (or :func:`actuator_group_dampers`) of the foils.
    g : float
        Gravity [m/s²].

    Returns
    -------
    ndarray, complex, shape (n, 2)
        ``[F3, F5]`` as in :func:`passive_foil_excitation`.
    """
    n = np.atleast_1d(omega).size
    return _group_sum([foil_wave_excitation(omega, b, x, z, g) for b, x, z in dampers if b], (n, 2), complex)
