"""Waves: spectra, sea-state presets, encounter mapping and seeded realisations.

Each public name is defined in one module and re-exported here.

Spectra and sea states (:mod:`.spectra`)
----------------------------------------
SeaState, nato_sea_state, NATO_SEA_STATES
    A sea state (Hs, modal period, spectrum family), the NATO presets.
ITTCSpectrum, JONSWAPSpectrum, make_spectrum, SPECTRA
    The wave spectra and the one constructor by family name.
spectral_moment, modal_period_from_mean_period, modal_period_from_zero_crossing_period
    Moments of a spectrum and the conversions between its periods.

Encounter (:mod:`.encounter`)
-----------------------------
encounter_frequency, wave_frequency, encounter_jacobian
    The Doppler map between wave and encounter frequency, its inverse and its Jacobian.
encounter_spectrum, encounter_peak_frequency
    The spectrum in encounter frequency and its peak.

Realisations (:mod:`.realisation`)
----------------------------------
WaveComponents, random_phase_components, synthesise
    Seeded random-phase components of a spectrum and the elevation they sum to.
"""

from .encounter import (encounter_frequency, encounter_jacobian, encounter_peak_frequency,
                        encounter_spectrum, wave_frequency)
from .realisation import WaveComponents, random_phase_components, synthesise
from .spectra import (NATO_SEA_STATES, SPECTRA, ITTCSpectrum, JONSWAPSpectrum, SeaState,
                      make_spectrum, modal_period_from_mean_period,
                      modal_period_from_zero_crossing_period, nato_sea_state, spectral_moment)

__all__ = [
    "NATO_SEA_STATES", "SPECTRA", "ITTCSpectrum", "JONSWAPSpectrum", "SeaState", "WaveComponents",
    "encounter_frequency", "encounter_jacobian", "encounter_peak_frequency", "encounter_spectrum",
    "make_spectrum", "modal_period_from_mean_period", "modal_period_from_zero_crossing_period",
    "nato_sea_state", "random_phase_components", "spectral_moment", "synthesise", "wave_frequency",
]
