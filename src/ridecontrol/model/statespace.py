"""The constant-coefficient vessel (paper eq. 5) as a python-control ``StateSpace`` with named signals.

This is the one module of :mod:`ridecontrol.model` that loads python-control. The
coefficient container and its matrices live in :mod:`ridecontrol.model.coefficients`:
import them from there (one import path, and no python-control for code that only
needs the coefficients).
"""

from __future__ import annotations

import control
import numpy as np

from .coefficients import HeavePitchCoefficients, state_space_matrices
from .dofs import CONTROL_INPUTS, MOTIONS, STATE_NAMES, WAVE_INPUTS

__all__ = ["vessel_statespace"]


def vessel_statespace(coeffs: HeavePitchCoefficients) -> control.StateSpace:
    """The constant-coefficient vessel of paper eq. 5 as a python-control system with named signals.

    Parameters
    ----------
    coeffs : HeavePitchCoefficients
        Constant coefficients, e.g. from :meth:`ridecontrol.vessel.vessel.VesselAtSpeed.coefficients`.

    Returns
    -------
    control.StateSpace
        Inputs ``F3, F5`` (wave force and moment) then ``F_u, M_u`` (control force and
        moment), states ``heave_velocity, pitch_velocity, heave, pitch``, outputs
        ``heave, pitch`` [m, rad]. Same matrices as :func:`state_space_matrices`.
    """
    a, b_wave, b_control = state_space_matrices(coeffs)
    c = np.zeros((2, 4))
    c[0, 2] = c[1, 3] = 1.0
    return control.ss(a, np.hstack([b_wave, b_control]), c, np.zeros((2, 4)),
                      inputs=list(WAVE_INPUTS + CONTROL_INPUTS), outputs=list(MOTIONS), states=list(STATE_NAMES))
