"""Motion statistics and motion sickness incidence (SPEC §8)."""

import math

import numpy as np
import pytest

from ridecontrol.metrics.motions import (mean_circular_frequency, peak, rms, significant_double_amplitude,
                                         vertical_acceleration_at)
from ridecontrol.metrics.msi import msi_from_mean_acceleration, msi_from_record


def test_sine_statistics():
    # A sine of amplitude A: RMS A/√2, 4σ = 2√2 A, peak A, mean frequency ω (to 1e-3).
    t = np.arange(0, 1000, 0.01)
    x = 2.0 * np.sin(0.9 * t)
    assert rms(x) == pytest.approx(2.0 / math.sqrt(2), rel=1e-3)
    assert significant_double_amplitude(x) == pytest.approx(4 * 2.0 / math.sqrt(2), rel=1e-3)
    assert peak(x) == pytest.approx(2.0, rel=1e-4)
    assert mean_circular_frequency(x, 0.01) == pytest.approx(0.9, rel=1e-3)


def test_vertical_acceleration_sign_convention():
    # z(x) = ξ3 − x ξ5 with pitch bow down: a bow-down pitch acceleration lowers the bow.
    assert vertical_acceleration_at(np.array([0.0]), np.array([0.1]), 40.0)[0] == pytest.approx(-4.0)
    assert vertical_acceleration_at(np.array([1.0]), np.array([0.1]), -30.0)[0] == pytest.approx(4.0)


def test_msi_is_fifty_percent_at_the_median_acceleration():
    # By construction MSI = 50 % when log10(ā/g) = μ = −0.819 + 2.32 (log10 ω)²; e.g. ω = 1 rad/s → ā = 10^−0.819 g.
    a_bar = 10 ** -0.819 * 9.81
    assert msi_from_mean_acceleration(a_bar, 1.0) == pytest.approx(50.0, abs=1e-9)
    # One standard deviation (0.4 in log10) above the median: Φ(1) = 84.13 %.
    assert msi_from_mean_acceleration(a_bar * 10**0.4, 1.0) == pytest.approx(84.134, abs=1e-3)


def test_msi_grows_with_acceleration_and_is_worst_near_1_rad_s():
    # Sensitivity to vertical motion peaks near 1 rad/s (≈0.167 Hz) in O'Hanlon & McCauley's data.
    assert msi_from_mean_acceleration(0.5, 1.0) < msi_from_mean_acceleration(1.0, 1.0)
    assert msi_from_mean_acceleration(1.0, 1.0) > msi_from_mean_acceleration(1.0, 3.0)
    assert msi_from_mean_acceleration(1.0, 1.0) > msi_from_mean_acceleration(1.0, 0.4)


def test_msi_from_gaussian_record_uses_mean_absolute_value():
    # For a Gaussian record ā = σ√(2/π); MSI from the record matches the formula with that ā (1 % in ā).
    rng = np.random.default_rng(0)
    t = np.arange(0, 3600, 0.05)
    w = rng.uniform(0.8, 1.2, 300)
    a = (np.sqrt(2 / 300) * np.cos(np.outer(t, w) + rng.uniform(0, 2 * np.pi, 300))).sum(axis=1)
    expected = msi_from_mean_acceleration(float(np.std(a) * math.sqrt(2 / math.pi)), mean_circular_frequency(a, 0.05))
    assert msi_from_record(a, 0.05) == pytest.approx(expected, rel=0.02)
