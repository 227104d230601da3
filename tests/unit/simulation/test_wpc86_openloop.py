"""Open-loop seakeeping of the shipped wpc86 vessel (issue 2 must-show figures)."""

import numpy as np
import pytest

from ridecontrol import load_vessel
from ridecontrol.metrics.summary import motion_statistics
from ridecontrol.simulation.frequency_domain import predicted_rms
from ridecontrol.simulation.openloop import simulate_open_loop
from ridecontrol.simulation.scenario import Scenario, design_coefficients
from ridecontrol.vessel.appendages import foil_damping_matrix, foil_heave_damping
from ridecontrol.waves import nato_sea_state


@pytest.fixture(scope="module")
def vessel():
    return load_vessel("wpc86")


@pytest.mark.parametrize("number", [4, 5, 6])
@pytest.mark.parametrize("speed", [14.475, 21.093])
def test_one_hour_rms_within_3_percent_of_frequency_domain(vessel, number, speed):
    # Issue 2: simulated RMS heave and pitch over one hour at 100 Hz within 3 % of the RAO × spectrum prediction
    # of the same constant-coefficient model (the paper's eq. 5 plant).
    scenario = Scenario(nato_sea_state(number), speed, duration=3600.0, seed=11, dt=0.01)
    coeffs = design_coefficients(vessel.at(scenario.speed), scenario)
    stats = motion_statistics(simulate_open_loop(vessel.at(scenario.speed), scenario, coeffs, plant="constant"))
    pred = predicted_rms(vessel.at(speed), scenario.wave_spectrum(), coeffs)
    for q in ("heave", "pitch"):
        assert float(stats["value"].sel(quantity=q, statistic="rms")) == pytest.approx(pred[q], rel=0.03), q


@pytest.mark.parametrize("number", [3, 6])
@pytest.mark.parametrize("speed", [14.475, 21.093])
def test_memory_plant_one_hour_rms_within_3_percent_of_frequency_dependent_prediction(vessel, number, speed):
    # Issue 9: the fluid-memory plant's one-hour RMS heave, pitch and bow vertical acceleration within 3 % of the
    # frequency-domain prediction with the data's A(ω_e), B(ω_e) and the same foil force law.
    scenario = Scenario(nato_sea_state(number), speed, duration=3600.0, seed=11, dt=0.01)
    stats = motion_statistics(simulate_open_loop(vessel.at(scenario.speed), scenario))
    pred = predicted_rms(vessel.at(speed), scenario.wave_spectrum())
    for q in ("heave", "pitch", "vertical_acceleration_bow"):
        assert float(stats["value"].sel(quantity=q, statistic="rms")) == pytest.approx(pred[q], rel=0.03), q


def test_ssn6_41kn_uncontrolled_bow_acceleration_below_0_7_g(vessel):
    # Issue 9 sanity figure: with frequency-dependent coefficients the uncontrolled RMS bow vertical acceleration
    # at SSN 6, 41 kn is below 0.7 g (the frozen coefficients predicted 1.34 g).
    scenario = Scenario(nato_sea_state(6), 21.093)
    pred = predicted_rms(vessel.at(21.093), scenario.wave_spectrum())
    assert pred["vertical_acceleration_bow"] < 0.7 * 9.81


def test_wave_record_reproduces_hs_on_the_vessel_band(vessel):
    # Issue 2: 4·std of the one-hour elevation record within 3 % of the requested Hs.
    scenario = Scenario(nato_sea_state(5), 21.093, duration=3600.0, seed=5, dt=0.01)
    ds = simulate_open_loop(vessel.at(scenario.speed), scenario)
    assert 4 * float(ds["wave_elevation"].std()) == pytest.approx(3.25, rel=0.03)


def test_foil_damping_is_the_lift_slope_damper():
    # b = n ½ρ A C_Lα U: two 8.8 m² foils, C_Lα = 3 /rad, U = 20 m/s → 2·½·1025·8.8·3·20 = 541 200 N s/m; the matrix
    # b[[1, −x], [−x, x²]] is singular and positive semi-definite (a single damper at x).
    b = foil_heave_damping(20.0, 2, 8.8, 3.0, 1025.0)
    assert b == pytest.approx(541200.0)
    m = foil_damping_matrix(b, 32.0)
    assert np.linalg.det(m) == pytest.approx(0.0, abs=1e-6 * b * b * 32**2)
    assert np.all(np.linalg.eigvalsh(m) >= -1e-9 * b)


def test_foil_lift_adds_damping_and_pitch_stiffness_only(vessel):
    # With and without the fixed foils, added mass is equal, B differs by the foil damper (1e-9) and C by the
    # lift of the pitch angle: C35 = b U, C55 = −x_T b U (α = −ξ5 for a foil fixed to the hull).
    from dataclasses import replace

    bare = replace(vessel, include_foil_damping=False)
    a, b = vessel.at(21.093).coefficients(1.5), bare.at(21.093).coefficients(1.5)
    np.testing.assert_array_equal(a.added_mass, b.added_mass)
    np.testing.assert_allclose(a.damping - b.damping, vessel.at(21.093).appendage_damping, rtol=1e-9)
    damper = vessel.at(21.093).appendage_damping[0, 0]
    x_t = vessel.actuator_layout.tfoil_x
    np.testing.assert_allclose(a.stiffness - b.stiffness, [[0, damper * 21.093], [0, -x_t * damper * 21.093]],
                               rtol=1e-9)
    np.testing.assert_array_equal(vessel.at(0.0).appendage_damping, np.zeros((2, 2)))
