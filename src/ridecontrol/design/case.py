"""The design case: the vessel at one speed in its design sea, as the WPC design sees it.

:func:`design_case` freezes the heave/pitch coefficients at the design encounter
frequency, finds the wave-induced motion band of the design sea
(:class:`~ridecontrol.design.weights.DisturbanceBand`) and the actuator authority at
the speed, and keeps the motion spectra for the linear RMS prediction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..actuators.actuator_set import actuator_geometry
from ..errors import require_range
from ..model.dofs import MOTIONS
from ..model.coefficients import HeavePitchCoefficients
from ..vessel.vessel import VesselAtSpeed
from ..waves import SeaState, encounter_frequency, encounter_jacobian, encounter_peak_frequency, make_spectrum
from .weights import ActuatorAuthority, DisturbanceBand, actuator_authority, disturbance_band

__all__ = ["DesignCase", "design_case"]


@dataclass(frozen=True)
class DesignCase:
    """Everything the WPC design needs at one speed and sea state.

    Parameters
    ----------
    coefficients : HeavePitchCoefficients
        Constant coefficients at the design encounter frequency.
    band : DisturbanceBand
        Wave-induced heave/pitch in the encounter band.
    authority : ActuatorAuthority
        Actuator force/moment authority at the speed.
    description : dict
        Speed, sea state, spectrum, design frequency (for metadata).
    encounter_grid : ndarray or None
        Encounter frequencies of ``motion_density`` [rad/s].
    motion_density : ndarray or None
        Complex wave-induced [heave, pitch] per √(rad/s), ``RAO √S_e`` (shape (n, 2)),
        for the linear RMS prediction :func:`ridecontrol.design.heave_pitch_loop.closed_loop_rms`.
    """

    coefficients: HeavePitchCoefficients
    band: DisturbanceBand
    authority: ActuatorAuthority
    description: dict
    encounter_grid: np.ndarray | None = None
    motion_density: np.ndarray | None = None


def design_case(vessel_at_speed: VesselAtSpeed, hs: float, tp: float, *, spectrum: str = "ittc",
                design_omega: float | None = None, sea_state_number: int | None = None,
                static_stiffness: bool = True) -> DesignCase:
    """Design case of a vessel at a speed (:class:`ridecontrol.vessel.vessel.VesselAtSpeed`) in a head sea.

    The constant coefficients are taken at ``design_omega`` (default: the peak of the
    encounter spectrum, as the paper does), with the fluid-memory fit's static
    stiffness moved into C (``VesselAtSpeed.coefficients(..., static_stiffness=True)``);
    the motion spectra use the same constant-coefficient model the controller
    is designed on.

    Parameters
    ----------
    vessel_at_speed : ridecontrol.vessel.vessel.VesselAtSpeed
        Vessel model (hydrodynamic data, mass, actuator layout) at its forward speed.
    hs, tp : float
        Significant wave height [m] and modal period [s].
    spectrum : str
        ``"ittc"`` or ``"jonswap"``.
    design_omega : float, optional
        Encounter frequency of the constant coefficients [rad/s].
    sea_state_number : int, optional
        NATO number, for the metadata only.
    static_stiffness : bool
        Move the fluid-memory fit's stiffness-like terms from A into C (default);
        False gives the paper's literal constant coefficients.

    Returns
    -------
    DesignCase
        The case.
    """
    vessel, speed = vessel_at_speed.vessel, vessel_at_speed.speed
    sea = SeaState(hs=hs, tp=tp, number=sea_state_number)
    spec = make_spectrum(spectrum, sea)
    g = vessel.g
    we_peak = encounter_peak_frequency(spec, speed, sea.peak_frequency, g)
    w_design = we_peak if design_omega is None else _positive("design_omega", design_omega)
    # Static stiffness of the fluid-memory fit in C (impedance at w_design unchanged): a design on the
    # frozen A(w_design) alone misses the low-frequency pitch-stiffness loss and diverges on the real plant.
    coeffs = vessel_at_speed.coefficients(w_design, static_stiffness=static_stiffness)
    lo, hi = vessel.omega_range
    omega = np.linspace(max(lo, 0.25 * sea.peak_frequency), min(hi, 4.0 * sea.peak_frequency), 600)
    rao = vessel_at_speed.raos(omega, coefficients=coeffs)
    we = encounter_frequency(omega, speed, g)
    s_wave = spec(omega)
    rao_vec = np.stack([rao[f"{m}_rao"].values for m in MOTIONS], axis=1)
    s_enc = s_wave / encounter_jacobian(omega, speed, g)
    motion_spectrum = np.abs(rao_vec) ** 2 * s_enc[:, None]
    band = disturbance_band(we, motion_spectrum)
    layout = vessel_at_speed.actuator_layout
    tfoil, tab = actuator_geometry(layout)
    authority = actuator_authority(speed, layout.tfoil_x, layout.tab_x, n_tfoils=layout.n_tfoils,
                                   n_tabs=layout.n_tabs, rho=vessel.rho,
                                   fin_area=tfoil.area, fin_span=tfoil.span,
                                   fin_max_angle=math.radians(min(-tfoil.fin_angle_deg[0], tfoil.fin_angle_deg[1])),
                                   tab_span=tab.span, tab_chord=tab.chord, tab_max_angle=math.radians(tab.angle_deg[1]),
                                   rate_limit=math.radians(tfoil.fin_rate_deg_s))
    description = {"vessel": vessel.name, "speed_ms": float(speed),
                   "hs_m": float(hs), "tp_s": float(tp), "sea_state": sea_state_number,
                   "spectrum": spectrum, "design_encounter_omega_rad_s": float(w_design),
                   "encounter_peak_rad_s": float(we_peak)}
    return DesignCase(coefficients=coeffs, band=band, authority=authority, description=description,
                      encounter_grid=we, motion_density=rao_vec * np.sqrt(s_enc)[:, None])


def _positive(field: str, value: float) -> float:
    """``value`` as a float, or InputError unless it is finite and > 0."""
    return require_range(field, value, 0.0, None, low_inclusive=False)
