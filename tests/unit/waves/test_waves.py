"""Wave spectra, encounter mapping and seeded realisations (SPEC §4)."""

import numpy as np
import pytest

from ridecontrol.errors import InputError
from ridecontrol.waves import (ITTCSpectrum, JONSWAPSpectrum, SeaState, encounter_frequency,
                               encounter_peak_frequency, encounter_spectrum, modal_period_from_mean_period,
                               modal_period_from_zero_crossing_period, nato_sea_state, random_phase_components,
                               spectral_moment, synthesise, wave_frequency)

WIDE = np.linspace(1e-3, 40.0, 400001)


def test_ittc_zeroth_moment_gives_hs():
    # m0 = A/(4B) = 487 Hs²/(4·1949) = Hs²/16.008: 4√m0 = Hs within 0.05 %.
    s = ITTCSpectrum(SeaState(3.25, 9.7))
    assert 4 * np.sqrt(spectral_moment(s, 0, WIDE)) == pytest.approx(3.25, rel=5e-4)


def test_ittc_peak_is_at_modal_period():
    # dS/dω = 0 at ω⁴ = 4B/5 = 1559.2/T0⁴, i.e. ω = 6.284/T0 ≈ 2π/T0 (0.02 %).
    s = ITTCSpectrum(SeaState(2.0, 8.8))
    w = np.linspace(0.3, 1.5, 200001)
    assert w[np.argmax(s(w))] == pytest.approx(2 * np.pi / 8.8, rel=5e-4)


def test_period_conversions_match_moment_ratios():
    # T1 = 2π m0/m1 and Tz = 2π √(m0/m2) of the two-parameter spectrum (ITTC: T0 = 1.296 T1 = 1.408 Tz).
    s = ITTCSpectrum(SeaState(2.0, 10.0))
    m0, m1, m2 = (spectral_moment(s, n, WIDE) for n in (0, 1, 2))
    assert modal_period_from_mean_period(2 * np.pi * m0 / m1) == pytest.approx(10.0, rel=2e-3)
    # m2 of the ω⁻⁵ tail converges slowly; 1 % is the truncation error at 40 rad/s.
    assert modal_period_from_zero_crossing_period(2 * np.pi * np.sqrt(m0 / m2)) == pytest.approx(10.0, rel=1e-2)
    assert modal_period_from_mean_period(1.0) == pytest.approx(1.296, abs=1e-3)


@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_jonswap_is_normalised_to_hs_and_peaks_at_tp(gamma):
    # Hs-normalised by construction: 4√m0 = Hs within 0.1 %; peak at 2π/Tp within 0.2 %.
    s = JONSWAPSpectrum(SeaState(5.0, 12.4), gamma=gamma)
    assert 4 * np.sqrt(spectral_moment(s, 0, WIDE)) == pytest.approx(5.0, rel=1e-3)
    w = np.linspace(0.2, 1.2, 100001)
    assert w[np.argmax(s(w))] == pytest.approx(2 * np.pi / 12.4, rel=2e-3)


def test_jonswap_with_gamma_one_is_pierson_moskowitz_shape():
    # γ = 1 removes the peak enhancement: the shape ω⁻⁵exp(−1.25(ωp/ω)⁴) is the ITTC one at equal Hs, Tp
    # (ITTC rounds 1.25(2π)⁴ = 1948.2 to 1949: 0.3 % of the peak density at most).
    sea = SeaState(3.0, 9.0)
    w = np.linspace(0.3, 3.0, 500)
    ittc = ITTCSpectrum(sea)(w)
    np.testing.assert_allclose(JONSWAPSpectrum(sea, gamma=1.0)(w), ittc, rtol=0, atol=3e-3 * ittc.max())


def test_nato_presets_and_unknown_sea_state():
    s5 = nato_sea_state(5)
    assert (s5.hs, s5.tp) == (3.25, 9.7)
    with pytest.raises(InputError, match="sea_state"):
        nato_sea_state(9)
    with pytest.raises(InputError, match="hs"):
        SeaState(-1.0, 9.0)


def test_encounter_mapping_round_trip_and_moment():
    # ω_e = ω + ω²U/g is inverted exactly; S_e dω_e = S dω keeps the zeroth moment (0.1 %).
    w = np.linspace(0.1, 2.5, 50)
    np.testing.assert_allclose(wave_frequency(encounter_frequency(w, 21.09), 21.09), w, rtol=1e-12)
    s = ITTCSpectrum(SeaState(3.25, 9.7))
    we = np.linspace(1e-3, 150.0, 600001)
    assert np.trapezoid(encounter_spectrum(s, we, 21.09), we) == pytest.approx(spectral_moment(s, 0, WIDE), rel=1e-3)


def test_encounter_peak_zero_speed_is_wave_peak():
    # At U = 0 the encounter spectrum is the wave spectrum.
    s = ITTCSpectrum(SeaState(3.25, 9.7))
    assert encounter_peak_frequency(s, 0.0, 2 * np.pi / 9.7) == pytest.approx(2 * np.pi / 9.7, rel=1e-3)


@pytest.mark.parametrize("number", [4, 5, 6])
def test_one_hour_record_reproduces_hs(number):
    # Issue 2: 4·std of a one-hour record within 3 % of the requested Hs (band 0.15–2.2 rad/s).
    sea = nato_sea_state(number)
    comps = random_phase_components(ITTCSpectrum(sea), 21.09, 3600.0, seed=7, omega_min=0.15, omega_max=2.2)
    eta = synthesise(comps, None, 0.05, 72000)
    assert 4 * eta.std() == pytest.approx(sea.hs, rel=0.03)


def test_synthesis_equals_direct_sum_of_harmonics():
    # The FFT synthesis is Re Σ c_k H_k e^{-iω_k t} evaluated directly (to 1e-9 relative).
    comps = random_phase_components(ITTCSpectrum(SeaState(2.0, 8.0)), 10.0, 200.0, 3, 0.3, 1.5)
    t = np.arange(400) * 0.5
    h = np.exp(1j * comps.omega)  # an arbitrary complex transfer
    direct = np.real((comps.amplitude * h)[None, :] * np.exp(-1j * np.outer(t, comps.encounter_omega))).sum(axis=1)
    np.testing.assert_allclose(synthesise(comps, h, 0.5, 400), direct, rtol=1e-9, atol=1e-9 * np.abs(direct).max())


def test_same_seed_same_record_and_no_repeat_inside_record():
    s = ITTCSpectrum(SeaState(3.25, 9.7))
    a = synthesise(random_phase_components(s, 21.09, 1800.0, 11, 0.15, 2.2), None, 0.1, 18000)
    b = synthesise(random_phase_components(s, 21.09, 1800.0, 11, 0.15, 2.2), None, 0.1, 18000)
    c = synthesise(random_phase_components(s, 21.09, 1800.0, 12, 0.15, 2.2), None, 0.1, 18000)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    # The realisation's period is the record length: halves of the record are uncorrelated.
    first, second = a[:9000], a[9000:]
    assert abs(np.corrcoef(first, second)[0, 1]) < 0.1


def test_rayleigh_amplitudes_have_the_right_mean_variance():
    # E|c|² = 2 S Δω: the mean variance over 40 seeds is within 3 % of m0 of the band.
    s = ITTCSpectrum(SeaState(3.0, 9.0))
    var = np.mean([random_phase_components(s, 0.0, 3600.0, k, 0.15, 2.2, random_amplitudes=True).variance
                   for k in range(40)])
    w = np.linspace(0.15, 2.2, 20001)
    assert var == pytest.approx(spectral_moment(s, 0, w), rel=0.03)
