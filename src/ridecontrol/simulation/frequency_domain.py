"""Frequency-domain prediction of motion statistics from RAOs and the wave spectrum.

For a linear model, the variance of a response r is ∫ |H_r(ω)|² S(ω) dω with
H_r the response per unit wave amplitude; velocities and accelerations carry
factors ω_e and ω_e² (derivatives in the encounter domain).
"""

from __future__ import annotations

import numpy as np

from ..model.coefficients import HeavePitchCoefficients
from ..vessel.vessel import VesselAtSpeed
from ..waves.encounter import encounter_frequency

__all__ = ["predicted_rms"]


def predicted_rms(vessel_at_speed: VesselAtSpeed, spectrum, coefficients: HeavePitchCoefficients | None = None,
                  n_omega: int = 4000) -> dict[str, float]:
    """RMS of heave, pitch, their rates and accelerations from the vessel's RAOs.

    With ``coefficients`` the RAOs are those of the constant-coefficient model
    (the ``constant`` plant); without, those of the frequency-dependent data
    A(ω_e), B(ω_e), which the fluid-memory plant reproduces. Both include the
    fixed foils' lift from the relative inflow (:mod:`ridecontrol.vessel.appendages`).

    The integral runs over the wave-frequency range of the vessel's data, the
    same band the time-domain simulation uses.

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The vessel at its forward speed.
    spectrum : callable
        Wave spectrum S(ω).
    coefficients : HeavePitchCoefficients, optional
        Constant coefficients (as in the constant plant); None: frequency-dependent.
    n_omega : int
        Number of integration points.

    Returns
    -------
    dict
        RMS of ``heave`` [m], ``pitch`` [rad], ``heave_velocity``, ``pitch_velocity``,
        ``heave_acceleration``, ``pitch_acceleration``, ``wave_elevation``, and
        ``vertical_acceleration_bow`` / ``_cg`` / ``_stern`` [m/s²].
    """
    vessel = vessel_at_speed.vessel
    w = np.linspace(*vessel.omega_range, n_omega)
    we = encounter_frequency(w, vessel_at_speed.speed, vessel.g)
    rao = vessel_at_speed.raos(w, coefficients=coefficients)
    s = spectrum(w)
    heave, pitch = rao["heave_rao"].values, rao["pitch_rao"].values

    def rms_of(h: np.ndarray) -> float:
        return float(np.sqrt(np.trapezoid(np.abs(h) ** 2 * s, w)))

    out = {"wave_elevation": rms_of(np.ones_like(w)), "heave": rms_of(heave), "pitch": rms_of(pitch),
           "heave_velocity": rms_of(we * heave), "pitch_velocity": rms_of(we * pitch),
           "heave_acceleration": rms_of(we**2 * heave), "pitch_acceleration": rms_of(we**2 * pitch)}
    for label, x in (("bow", vessel.x_bow), ("cg", 0.0), ("stern", vessel.x_transom)):
        out[f"vertical_acceleration_{label}"] = rms_of(we**2 * (heave - x * pitch))
    return out
