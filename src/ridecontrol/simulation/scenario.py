"""A simulation scenario and the wave forcing it implies.

The scenario is full scale; :mod:`ridecontrol.simulation.results` converts
results to model scale where the user asked for it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import KNOT
from ..errors import InputError, require_range
from ..model.coefficients import HeavePitchCoefficients
from ..vessel.plant import PLANT_KINDS, LinearPlant
from ..vessel.vessel import VesselAtSpeed
from ..waves.encounter import encounter_peak_frequency
from ..waves.realisation import WaveComponents, random_phase_components, synthesise
from ..waves.spectra import SeaState, make_spectrum

__all__ = ["Scenario", "WaveForcing", "check_scenario_speed", "design_coefficients", "flown_plant", "memory_plant",
           "wave_forcing"]


@dataclass(frozen=True)
class Scenario:
    """What to simulate: sea, speed, record length and randomness.

    Parameters
    ----------
    sea_state : SeaState
        Hs and modal period (full scale).
    speed : float
        Forward speed [m/s] (full scale).
    duration : float
        Record length [s].
    seed : int
        Seed of the wave phases.
    spectrum : str
        ``"ittc"`` or ``"jonswap"``.
    dt : float
        Integration (output) step [s].
    design_encounter_omega : float or None
        Encounter frequency of the constant coefficients; None → the peak of
        the encounter spectrum.
    random_amplitudes : bool
        Rayleigh amplitudes instead of deterministic ones.
    """

    sea_state: SeaState
    speed: float
    duration: float = 3600.0
    seed: int = 1
    spectrum: str = "ittc"
    dt: float = 0.01
    design_encounter_omega: float | None = None
    random_amplitudes: bool = False

    def __post_init__(self) -> None:
        require_range("speed", self.speed, 0.0, None, unit="m/s")
        require_range("duration", self.duration, 0.0, 48 * 3600.0, low_inclusive=False, unit="s")
        require_range("dt", self.dt, 0.0, 1.0, low_inclusive=False, unit="s")
        if int(self.seed) != self.seed or self.seed < 0:
            raise InputError("seed", f"must be a non-negative integer, got {self.seed!r}")
        make_spectrum(self.spectrum, self.sea_state)  # validates the name
        # The record is a whole number of steps (it is also the realisation's period).
        object.__setattr__(self, "duration", max(1, round(self.duration / self.dt)) * self.dt)

    @property
    def n_samples(self) -> int:
        """Number of output samples (the record spans [0, duration))."""
        return int(round(self.duration / self.dt))

    def wave_spectrum(self):
        """The wave spectrum object of this scenario."""
        return make_spectrum(self.spectrum, self.sea_state)

    def encounter_omega_for_design(self, g: float) -> float:
        """The encounter frequency of the constant coefficients [rad/s].

        Parameters
        ----------
        g : float
            Gravity of the vessel's data [m/s²] (the one :func:`ridecontrol.design.case.design_case` uses).

        Returns
        -------
        float
            ``design_encounter_omega``, else the peak of the encounter spectrum.
        """
        if self.design_encounter_omega is not None:
            return float(self.design_encounter_omega)
        return encounter_peak_frequency(self.wave_spectrum(), self.speed, self.sea_state.peak_frequency, g)

    def attrs(self) -> dict:
        """Scenario as NetCDF global attributes."""
        return {"hs": self.sea_state.hs, "tp": self.sea_state.tp,
                "sea_state": -1 if self.sea_state.number is None else int(self.sea_state.number),
                "speed": self.speed, "speed_kn": self.speed / KNOT, "duration": self.duration,
                "dt": self.dt, "seed": int(self.seed), "spectrum": self.spectrum,
                "random_amplitudes": int(self.random_amplitudes), "wave_direction": float(np.pi)}


@dataclass(frozen=True)
class WaveForcing:
    """Sampled wave elevation and excitation for a scenario.

    Parameters
    ----------
    time : ndarray
        Sample times [s].
    elevation : ndarray
        Wave elevation at the origin (moving with the ship) [m].
    force : ndarray, shape (n, 2)
        Wave force F3 [N] and moment F5 [N m].
    components : WaveComponents
        The harmonic components used.
    excitation : ndarray, shape (n_components, 2)
        Complex excitation per unit amplitude of each component.
    """

    time: np.ndarray
    elevation: np.ndarray
    force: np.ndarray
    components: WaveComponents
    excitation: np.ndarray


def check_scenario_speed(vessel_at_speed: VesselAtSpeed, scenario: Scenario) -> VesselAtSpeed:
    """Raise :class:`InputError` unless the vessel is at the scenario's speed.

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The vessel at a speed.
    scenario : Scenario
        The run whose speed it must be.

    Returns
    -------
    VesselAtSpeed
        ``vessel_at_speed``.
    """
    if vessel_at_speed.speed != float(scenario.speed):
        raise InputError("speed", f"the vessel is at {vessel_at_speed.speed:g} m/s, the scenario at "
                                  f"{scenario.speed:g} m/s: build it with vessel.at(scenario.speed)")
    return vessel_at_speed


def wave_forcing(vessel_at_speed: VesselAtSpeed, scenario: Scenario) -> WaveForcing:
    """Seeded wave elevation and excitation time series for a scenario.

    Components are limited to the wave-frequency range of the vessel's data.

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The vessel at the scenario's speed (provides excitation per unit amplitude).
    scenario : Scenario
        Sea, speed, record length, step and seed of the realisation.

    Returns
    -------
    WaveForcing
        The sampled forcing.
    """
    vessel = check_scenario_speed(vessel_at_speed, scenario).vessel
    w_lo, w_hi = vessel.omega_range
    comps = random_phase_components(scenario.wave_spectrum(), scenario.speed, scenario.duration, scenario.seed,
                                    w_lo, w_hi, random_amplitudes=scenario.random_amplitudes, g=vessel.g)
    exc = vessel_at_speed.excitation(comps.omega)
    n = scenario.n_samples
    elevation = synthesise(comps, None, scenario.dt, n)
    force = synthesise(comps, exc, scenario.dt, n)
    return WaveForcing(time=np.arange(n) * scenario.dt, elevation=elevation, force=force,
                       components=comps, excitation=exc)


def design_coefficients(vessel_at_speed: VesselAtSpeed, scenario: Scenario) -> HeavePitchCoefficients:
    """Constant coefficients of the scenario's design encounter frequency.

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The vessel at the scenario's speed, whose hydrodynamic data are frozen.
    scenario : Scenario
        Its speed and :meth:`Scenario.encounter_omega_for_design` (with the vessel's g) fix the coefficients.

    Returns
    -------
    HeavePitchCoefficients
        Coefficients at ``scenario.encounter_omega_for_design(g)``.
    """
    g = check_scenario_speed(vessel_at_speed, scenario).vessel.g
    return vessel_at_speed.coefficients(scenario.encounter_omega_for_design(g))


def memory_plant(vessel_at_speed: VesselAtSpeed, added_mass_scale: np.ndarray | None = None,
                 damping_scale: np.ndarray | None = None) -> LinearPlant:
    """The fluid-memory plant of a vessel at a speed (Cummins' equation, fixed foils included).

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The vessel at its speed, which builds the plant (:meth:`VesselAtSpeed.perturbed_memory_plant`).
    added_mass_scale, damping_scale : ndarray, shape (2, 2), optional
        Factors on the data's A_kj(ω), B_kj(ω) (robustness studies); the fit is then redone.

    Returns
    -------
    LinearPlant
        The plant; without scales the vessel's nominal :attr:`VesselAtSpeed.memory_plant`, built once.
    """
    return vessel_at_speed.perturbed_memory_plant(added_mass_scale, damping_scale)


def flown_plant(vessel_at_speed: VesselAtSpeed, scenario: Scenario, kind: str = "memory",
                coefficients: HeavePitchCoefficients | None = None) -> LinearPlant:
    """The time-domain plant of a run: ``"memory"`` (Cummins) or ``"constant"`` (paper eq. 5).

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The vessel at the scenario's speed, which builds the plant.
    scenario : Scenario
        Its design frequency for the constant plant.
    kind : str
        One of :data:`ridecontrol.vessel.plant.PLANT_KINDS`.
    coefficients : HeavePitchCoefficients, optional
        Coefficients of the constant plant (default :func:`design_coefficients`).

    Returns
    -------
    LinearPlant
        The plant.
    """
    if kind not in PLANT_KINDS:
        raise InputError("plant", f"must be one of {', '.join(PLANT_KINDS)}, got {kind!r}")
    if kind == "memory":
        return check_scenario_speed(vessel_at_speed, scenario).memory_plant
    if coefficients is not None:
        return LinearPlant.from_coefficients(coefficients)
    g = check_scenario_speed(vessel_at_speed, scenario).vessel.g
    return vessel_at_speed.constant_plant(scenario.encounter_omega_for_design(g))
