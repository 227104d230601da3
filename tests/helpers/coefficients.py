"""Synthetic heave/pitch coefficients shared by the design tests (not the wpc86 data)."""

from __future__ import annotations

import math

import numpy as np

from ridecontrol.model.coefficients import HeavePitchCoefficients

MASS = 740e3
"""Displacement mass of the synthetic catamaran [kg]."""

LWL = 85.66
"""Its waterline length [m]."""


def wpc_like_coefficients() -> HeavePitchCoefficients:
    """86 m, 740 t catamaran-like coefficients: A33 = M, A55 = 0.8 I55, 5 s natural periods,
    damping ratio 0.25, small non-symmetric couplings (forward speed)."""
    inertia = MASS * (0.26 * LWL) ** 2
    a = np.array([[MASS, -0.04 * MASS * LWL], [-0.06 * MASS * LWL, 0.8 * inertia]])
    a1 = np.diag([MASS, inertia]) + a
    wn = 2 * math.pi / 5.0
    c = np.array([[a1[0, 0] * wn**2, -0.05 * a1[0, 0] * wn**2 * LWL],
                  [-0.05 * a1[0, 0] * wn**2 * LWL, a1[1, 1] * wn**2]])
    b = np.array([[0.5 * wn * a1[0, 0], 0.025 * wn * a1[0, 0] * LWL],
                  [-0.02 * wn * a1[0, 0] * LWL, 0.5 * wn * a1[1, 1]]])
    return HeavePitchCoefficients(np.diag([MASS, inertia]), a, b, c, encounter_omega=1.5, speed=21.09)
