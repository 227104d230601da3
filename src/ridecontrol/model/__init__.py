"""The vessel's data types, below every package that computes with them.

``ridecontrol.model`` owns the particulars and actuator layout of a vessel, the
names of its degrees of freedom and signals (:mod:`~ridecontrol.model.dofs`), the
container of heave/pitch coefficients with its matrices
(:mod:`~ridecontrol.model.coefficients`) and their python-control form
(:func:`ridecontrol.model.statespace.vessel_statespace`, imported from its module:
it is the one part that loads python-control, so the package does not load it).
It imports only ``ridecontrol.constants`` and ``ridecontrol.errors``, so ``hydro``,
``actuators`` and ``vessel`` can all build on it (layers: ``docs/architecture.md``).

VesselParticulars, ActuatorLayout (:mod:`.vessel_types`)
    A vessel's main particulars, and the positions and sizes of its actuators.
HeavePitchCoefficients (:mod:`.coefficients`)
    Mass, damping and restoring coefficients of heave and pitch at one encounter frequency.
state_space_matrices, frequency_response, motion_impedance (:mod:`.coefficients`)
    Their state-space matrices, RAO and impedance.
DOFS, MOTIONS, STATE_NAMES, CONTROL_INPUTS, WAVE_INPUTS (:mod:`.dofs`)
    The names of the degrees of freedom, motions, states and signals.
"""

from .coefficients import HeavePitchCoefficients, frequency_response, motion_impedance, state_space_matrices
from .dofs import CONTROL_INPUTS, DOFS, MOTIONS, STATE_NAMES, WAVE_INPUTS
from .vessel_types import ActuatorLayout, VesselParticulars

__all__ = ["CONTROL_INPUTS", "DOFS", "MOTIONS", "STATE_NAMES", "WAVE_INPUTS", "ActuatorLayout",
           "VesselParticulars", "HeavePitchCoefficients", "frequency_response", "motion_impedance",
           "state_space_matrices"]
