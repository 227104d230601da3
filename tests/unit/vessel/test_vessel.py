"""Vessel model: coefficients, RAOs and the state space of paper eq. 5."""

import numpy as np
import pytest

from ridecontrol.errors import DataFileError, InputError
from ridecontrol.hydro.dataset import validate_hydro_dataset
from ridecontrol.model.coefficients import (HeavePitchCoefficients, frequency_response, coupled_natural_frequencies,
                                            state_space_matrices)
from ridecontrol.vessel.checks import check_vessel_data, foil_damping_by_speed
from ridecontrol.vessel.vessel import Vessel


@pytest.fixture(scope="module")
def vessel(synthetic_hydro):
    return Vessel(name="synthetic", hydro=synthetic_hydro)


def test_state_space_matches_equation_of_motion(vessel):
    # ẋ = A x + B F must reproduce A1 q̈ + B1 q̇ + C1 q = F for an arbitrary state and force (1e-12).
    c = vessel.at(21.1).coefficients(1.5)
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
    c = vessel.at(10.0).coefficients(1.0)
    a, bw, _ = state_space_matrices(c)
    for w in (0.3, 1.0, 2.5):
        ss = np.linalg.solve(-1j * w * np.eye(4) - a, bw)[2:]
        np.testing.assert_allclose(frequency_response(c, [w])[0], ss, rtol=1e-10)


def test_long_wave_limits_of_raos(vessel):
    # Long waves: the ship follows the surface, heave RAO → 1 and pitch RAO/(k a) → 1 (within 5 % at ω = 0.18).
    rao = vessel.at(0.0).raos(np.array([0.18]))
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
        vessel.at(30.0).coefficients(1.0)


def test_positions_from_attributes(vessel):
    assert vessel.x_bow == pytest.approx(85.66 - 39.0)
    assert vessel.x_transom == pytest.approx(-39.0)
    assert vessel.actuator_layout.tfoil_x == 32.0


def test_stored_speed_accepts_its_whole_encounter_range(vessel, synthetic_hydro):
    # At a stored speed the coefficients come from that speed's own grid: its lowest encounter frequency is valid
    # and the value equals the stored one (1e-12).
    low = float(synthetic_hydro["encounter_omega"].sel(forward_speed=0.0).values[0])
    c = vessel.at(0.0).coefficients(low)
    stored = synthetic_hydro["added_mass"].sel(forward_speed=0.0).isel(omega=0)
    assert c.added_mass[0, 0] == pytest.approx(float(stored.sel(radiating_dof="Heave", influenced_dof="Heave")),
                                              rel=1e-12)


def _cross_damping_unstable(ds):
    """A copy with B35 = B53 += 5 sqrt(B33 B55) at the top speed: positive diagonals, unstable vessel."""
    bad = ds.copy(deep=True)
    b = bad["radiation_damping"].values
    x = 5.0 * np.sqrt(b[-1, :, 0, 0] * b[-1, :, 1, 1])
    b[-1, :, 0, 1] += x
    b[-1, :, 1, 0] += x
    return bad


def test_hydro_validation_leaves_stability_to_the_vessel_check(synthetic_hydro):
    """validate_hydro_dataset (hull rules only) accepts a vessel that is unstable with its foils held
    still; check_vessel_data refuses it with the field 'stability' and the speed."""
    bad = _cross_damping_unstable(synthetic_hydro)
    assert validate_hydro_dataset(bad, source="bad.nc") is bad
    with pytest.raises(DataFileError, match=r"bad\.nc:stability: the uncontrolled vessel is unstable at 21\.1 m/s"):
        check_vessel_data(bad, source="bad.nc")
    assert check_vessel_data(synthetic_hydro) is synthetic_hydro


def test_foil_damping_of_the_check_is_the_vessels(synthetic_hydro, vessel):
    """The stability check adds exactly the damping the Vessel adds (zero at rest, the foils' above)."""
    damping = foil_damping_by_speed(synthetic_hydro)
    for speed, matrix in damping.items():
        np.testing.assert_array_equal(matrix, vessel.at(speed).appendage_damping)
    assert not np.any(damping[0.0]) and damping[max(damping)][0, 0] > 0.0
