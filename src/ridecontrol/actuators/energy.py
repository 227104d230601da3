"""Servo driving-energy model of one control surface (paper eq. 10–21).

The servo of a surface turning from angle ``a`` (step k) to ``b`` (step k+1) over Δt
must overcome (paper eq. 11–15, written here with every moment opposing the
deflection, which is what the paper's sign mix intends):

* the hydrodynamic hinge moment ``M_R = ½ρ A U² (∂C_M/∂α) l_p · θ`` (eq. 12),
* the inertia moment ``M_j = j·ω̇`` (eq. 13), taken constant over the step with
  ``ω̇ = (b − a)/Δt²`` — the angular acceleration that brings the surface from rest
  to the step's mean rate within the step,
* the recovery moment ``M_h = h·θ`` (eq. 14),
* friction, 10 % of the other three (eq. 15), i.e. a factor 1.1 on their sum.

The energy is the servo's work ``ΔJ = ∫_a^b M(θ) dθ`` (eq. 10, 21) with the linear
moments integrated exactly::

    ΔJ = (1 + f) · [ ½·K·(b² − a²) + (j/Δt²)·(b − a)² ],   K = ½ρAU²(∂C_M/∂α)l_p + h

It is the net mechanical work, as in the paper: negative when the hinge moment
drives the surface back towards neutral. As a function of ``b`` it is a convex
parabola (K > 0 or j > 0), which makes the allocation problem well posed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

__all__ = ["DEFAULT_FRICTION_FRACTION", "HingeMomentModel", "surface_energy"]

DEFAULT_FRICTION_FRACTION: float = 0.1
"""Friction moment as a fraction of the other three moments (paper eq. 15, 20)."""


@dataclass(frozen=True)
class HingeMomentModel:
    """Constants of the servo moment model of one surface (paper eq. 12–15).

    Parameters
    ----------
    moment_slope : float
        ∂C_M/∂α, the torque-coefficient slope on the surface area [1/rad].
    lever : float
        l_p (or l_q): distance from the hydrodynamic centre of pressure to the
        shaft [m].
    inertia : float
        j: moment of inertia of the surface about its shaft, including added
        inertia [kg m²].
    recovery : float
        h: recovery (centring) stiffness of the actuator [N m/rad].
    friction_fraction : float
        f: friction as a fraction of the other moments (paper: 0.1).
    """

    moment_slope: float
    lever: float
    inertia: float
    recovery: float
    friction_fraction: float = DEFAULT_FRICTION_FRACTION

    def __post_init__(self) -> None:
        for name in ("moment_slope", "lever", "inertia", "recovery", "friction_fraction"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise InputError(name, f"must be a finite number >= 0, got {v!r}")
        if self.inertia == 0.0 and self.moment_slope * self.lever == 0.0 and self.recovery == 0.0:
            raise InputError("inertia", "a hinge-moment model needs inertia, stiffness or recovery > 0")

    def stiffness(self, area: float, speed: float, rho: float) -> float:
        """K = ½ρU²·A·(∂C_M/∂α)·l_p + h [N m/rad] (paper eq. 12 and 14).

        Parameters
        ----------
        area : float
            Surface area the moment coefficient refers to [m²].
        speed : float
            Ship speed [m/s].
        rho : float
            Water density [kg/m³].
        """
        return 0.5 * rho * speed * speed * area * self.moment_slope * self.lever + self.recovery

    def scaled(self, scale: float) -> "HingeMomentModel":
        """The same surface at Froude scale 1:``scale`` (lever ÷λ, j ÷λ⁵, h ÷λ⁴).

        Parameters
        ----------
        scale : float
            Froude scale ratio λ.

        Returns
        -------
        HingeMomentModel
            The scaled model.
        """
        return HingeMomentModel(self.moment_slope, self.lever / scale, self.inertia / scale**5,
                                self.recovery / scale**4, self.friction_fraction)


def surface_energy(stiffness: float, inertia: float, friction_fraction: float,
                   previous: float, new: float, dt: float) -> float:
    """Driving energy ΔJ of one surface moving from ``previous`` to ``new`` [J].

    Works on floats and, element-wise, on numpy arrays.

    Parameters
    ----------
    stiffness : float
        K [N m/rad] (see :meth:`HingeMomentModel.stiffness`).
    inertia : float
        j [kg m²].
    friction_fraction : float
        f [-].
    previous, new : float or ndarray
        Angles at steps k and k+1 [rad].
    dt : float
        Step Δt [s].

    Returns
    -------
    float or ndarray
        ``(1+f)·[½K(b²−a²) + j(b−a)²/Δt²]``.
    """
    d = new - previous
    return (1.0 + friction_fraction) * (0.5 * stiffness * (new * new - previous * previous)
                                        + inertia * d * d / (dt * dt))
