"""The vessel's data types, below every package that computes with them.

``ridecontrol.model`` owns the particulars and actuator layout of a vessel, the
names of its degrees of freedom and signals, and the container of heave/pitch
coefficients with its state-space form. It imports only ``ridecontrol.constants``
and ``ridecontrol.errors``, so ``hydro``, ``actuators`` and ``vessel`` can all build
on it (layers: ``docs/architecture.md``).
"""

from .dofs import CONTROL_INPUTS, DOFS, MOTIONS, STATE_NAMES, WAVE_INPUTS
from .particulars import ActuatorLayout, VesselParticulars
from .statespace import (HeavePitchCoefficients, frequency_response, motion_impedance, state_space_matrices,
                         vessel_statespace)

__all__ = ["CONTROL_INPUTS", "DOFS", "MOTIONS", "STATE_NAMES", "WAVE_INPUTS", "ActuatorLayout",
           "VesselParticulars", "HeavePitchCoefficients", "frequency_response", "motion_impedance",
           "state_space_matrices", "vessel_statespace"]
