"""The paper's §3 stability check of a vessel with its ride-control actuators.

Paper §3: ``l_F ρ A_F C_LF(α_Fmax) U² + l_T ρ A_T C_LT(α_Tmax) U² < ∇·GM·ξ5max`` —
the largest pitch moment the actuators can produce must stay below the hydrostatic
restoring moment at the largest pitch angle, so the RCS cannot overpower the
hull's pitch stability. The left side is the paper's: both units of each actuator
(``2·½ = 1``), with the magnitudes added, at the T-foil lift of largest magnitude —
over fin *and* flap deflections by default (worst case), or, with
``include_flap=False``, the paper's literal ``C_LT(α_Tmax)`` at full fin angle with the
flap neutral — and the tab at full deflection. The right side is ``C55·ξ5max`` with the pitch restoring
coefficient ``C55 = ρ g ∇ GM_L``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..constants import GRAVITY
from ..errors import InputError
from .actuator_set import ActuatorSet

__all__ = ["StabilityReport", "pitch_stiffness_from_gml", "stability_check"]


@dataclass(frozen=True)
class StabilityReport:
    """Outcome of the §3 check.

    Parameters
    ----------
    actuator_moment : float
        Paper's left side: |x_F|·F_F,max + |x_T|·|F_T|max [N m].
    restoring_moment : float
        C55·ξ5max [N m].
    margin : float
        restoring − actuator moment [N m]; > 0 means the inequality holds.
    margin_ratio : float
        restoring / actuator moment [-].
    satisfied : bool
        Whether the inequality holds.
    """

    actuator_moment: float
    restoring_moment: float
    margin: float
    margin_ratio: float
    satisfied: bool


def pitch_stiffness_from_gml(mass: float, gm_l: float, gravity: float = GRAVITY) -> float:
    """C55 = m·g·GM_L [N m/rad] (= ρ g ∇ GM_L).

    Parameters
    ----------
    mass : float
        Displacement mass [kg].
    gm_l : float
        Longitudinal metacentric height [m].
    gravity : float
        g [m/s²].
    """
    if not (mass > 0 and gm_l > 0):
        raise InputError("gm_l", f"mass and GM_L must be > 0, got {mass!r}, {gm_l!r}")
    return mass * gravity * gm_l


def stability_check(actuators: ActuatorSet, pitch_stiffness: float, max_pitch: float, *,
                    include_flap: bool = True) -> StabilityReport:
    """Evaluate the paper's §3 stability inequality at the set's speed.

    Parameters
    ----------
    actuators : ActuatorSet
        Actuators at the speed of interest.
    pitch_stiffness : float
        Hydrostatic pitch restoring coefficient C55 [N m/rad], > 0.
    max_pitch : float
        Largest pitch angle ξ5max considered [rad], > 0.
    include_flap : bool
        True: worst T-foil lift over every fin/flap combination within the limits;
        False: the paper's C_LT at the fin's angle limits with the flap at 0.

    Returns
    -------
    StabilityReport
    """
    if not (math.isfinite(pitch_stiffness) and pitch_stiffness > 0):
        raise InputError("pitch_stiffness", f"must be > 0 N m/rad, got {pitch_stiffness!r}")
    if not (math.isfinite(max_pitch) and 0 < max_pitch < math.pi / 2):
        raise InputError("max_pitch", f"must be in (0, pi/2) rad, got {max_pitch!r}")
    if include_flap:
        c_lo, c_hi = actuators.tfoil.lift.range_on(*actuators.effective_angle_range)
    else:
        c_lo, c_hi = actuators.tfoil.lift.range_on(actuators.limits.lower[0], actuators.limits.upper[0])
    tab_cl = actuators.tab.lift.value(actuators.limits.upper[2])
    m_t = abs(actuators.tfoil.x) * actuators.tfoil_force_per_cl * max(abs(c_lo), abs(c_hi))
    m_f = abs(actuators.tab.x) * actuators.tab_force_per_cl * abs(tab_cl)
    lhs = m_t + m_f
    rhs = pitch_stiffness * max_pitch
    return StabilityReport(lhs, rhs, rhs - lhs, rhs / lhs, lhs < rhs)
