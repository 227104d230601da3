"""Vessel model: coefficients, RAOs and the state space of paper eq. 5."""

import numpy as np
import pytest

from ridecontrol.errors import InputError
from ridecontrol.model.statespace import (HeavePitchCoefficients, frequency_response, coupled_natural_frequencies,
                                           state_space_matrices)
from ridecontrol.vessel.vessel import Vessel


@pytest.fixture(scope="module")
def vessel(synthetic_hydro):
    return Vessel(name="synthetic", hydro=synthetic_hydro)


def test_state_space_matches_equation_of_motion(vessel):
    # ẋ = A x + B F must reproduce A1 q̈ + B1 q̇ + C1 q = F for an arbitrary state and force (1e-12).
    c = vessel.coefficients(21.1, 1.5)
    a, bw, bu = state_space_matrices(c)
    rng = np.random.default_rng(0)
    x, f = rng.normal(size=4), rng.normal(size=2) * 1e6
    qdd = (a @ x + bw @ f)[:2]
    lhs = c.total_inertia @ qdd + c.damping @ x[:2] + c.stiffness @ x[2:]
    np.testing.assert_allclose(lhs, f, rtol=1e-10)
    np.testing.assert_array_equal(bw, bu)
    np.testing.assert_array_equal((a @ x)[2:], x[:2])


def test_frequency_response_is_the_state_space_transfer(vessel):
    # H(ω) = [−ω²A1 − iωB1 + C1]⁻¹ equals C (−iωI − A)⁻¹ B in the e^{−iωt} convention (1e-10).
    c = vessel.coefficients(10.0, 1.0)
    a, bw, _ = state_space_matrices(c)
    for w in (0.3, 1.0, 2.5):
        ss = np.linalg.solve(-1j * w * np.eye(4) - a, bw)[2:]
        np.testing.assert_allclose(frequency_response(c, [w])[0], ss, rtol=1e-10)


def test_long_wave_limits_of_raos(vessel):
    # Long waves: the ship follows the surface, heave RAO → 1 and pitch RAO/(k a) → 1 (within 5 % at ω = 0.18).
    rao = vessel.raos(np.array([0.18]), 0.0)
    k = 0.18**2 / 9.81
    assert abs(rao["heave_rao"].values[0]) == pytest.approx(1.0, rel=0.05)
    assert abs(rao["pitch_rao"].values[0]) / k == pytest.approx(1.0, rel=0.05)


def test_natural_frequencies_uncoupled_limit():
    # With no coupling, ω_n = √(C/(M+A)) for each dof exactly.
    c = HeavePitchCoefficients(np.diag([2.0, 3.0]), np.diag([1.0, 1.0]), np.zeros((2, 2)), np.diag([12.0, 36.0]), 1, 0)
    np.testing.assert_allclose(coupled_natural_frequencies(c), [2.0, 3.0])


def test_perturbed_scales_only_added_mass_and_damping():
    c = HeavePitchCoefficients(np.eye(2), np.ones((2, 2)), 2 * np.ones((2, 2)), np.eye(2), 1.0, 0.0)
    p = c.perturbed(np.full((2, 2), 1.2), np.full((2, 2), 0.8))
    np.testing.assert_allclose(p.added_mass, 1.2)
    np.testing.assert_allclose(p.damping, 1.6)
    np.testing.assert_array_equal(p.stiffness, c.stiffness)


def test_speed_outside_data_is_an_input_error(vessel):
    with pytest.raises(InputError, match=r"speed.*outside the allowed range \[0, 21.1\]"):
        vessel.coefficients(30.0, 1.0)


def test_positions_from_attributes(vessel):
    assert vessel.x_bow == pytest.approx(85.66 - 39.0)
    assert vessel.x_transom == pytest.approx(-39.0)
    assert vessel.actuator_layout.tfoil_x == 32.0


def test_stored_speed_accepts_its_whole_encounter_range(vessel, synthetic_hydro):
    # At a stored speed the coefficients come from that speed's own grid: its lowest encounter frequency is valid
    # and the value equals the stored one (1e-12).
    low = float(synthetic_hydro["encounter_omega"].sel(forward_speed=0.0).values[0])
    c = vessel.coefficients(0.0, low)
    stored = synthetic_hydro["added_mass"].sel(forward_speed=0.0).isel(omega=0)
    assert c.added_mass[0, 0] == pytest.approx(float(stored.sel(radiating_dof="Heave", influenced_dof="Heave")),
                                              rel=1e-12)
