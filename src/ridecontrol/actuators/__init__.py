"""Ride-control actuators: T-foils (fin + flap) and trim tabs, lift tables, servo, driving energy.

See ``docs/actuators.md``. Each public name is defined in one module and re-exported here.

ActuatorSet, ActuatorLimits (:mod:`.actuator_set`)
    The vessel's actuators with their geometry, and their angle and rate limits.
TFoil, TrimTab, default_tfoil, default_trim_tab (:mod:`.foils`)
    One T-foil or trim tab, and the wpc86 defaults.
LiftCurve, tfoil_lift_curve, trim_tab_lift_curve (:mod:`.lift`)
    Lift against angle of attack, and the tables of the T-foil and trim tab.
Servo, servo_step (:mod:`.servo`)
    Second-order servo dynamics with angle and rate limits, and one step of them.
HingeMomentModel, surface_energy (:mod:`.energy`)
    Hinge moments and the driving energy of a surface.
StabilityReport, stability_check, pitch_stiffness_from_gml (:mod:`.stability`)
    Whether the foils' lift keeps the hydrostatic pitch stiffness positive.
"""

from .actuator_set import ActuatorLimits, ActuatorSet
from .energy import HingeMomentModel, surface_energy
from .foils import TFoil, TrimTab, default_tfoil, default_trim_tab
from .lift import LiftCurve, tfoil_lift_curve, trim_tab_lift_curve
from .servo import Servo, servo_step
from .stability import StabilityReport, pitch_stiffness_from_gml, stability_check

__all__ = [
    "ActuatorLimits", "ActuatorSet", "HingeMomentModel", "surface_energy", "TFoil", "TrimTab",
    "default_tfoil", "default_trim_tab", "LiftCurve", "tfoil_lift_curve", "trim_tab_lift_curve",
    "Servo", "servo_step", "StabilityReport", "pitch_stiffness_from_gml", "stability_check",
]
