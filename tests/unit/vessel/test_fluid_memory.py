"""Fluid-memory (Cummins) plant and the foils' relative-inflow lift (issue 9)."""

from dataclasses import replace

import numpy as np
import pytest

from ridecontrol import load_vessel
from ridecontrol.simulation.scenario import memory_plant
from ridecontrol.vessel.appendages import foil_damping_matrix, foil_heave_damping, foil_wave_excitation
from ridecontrol.vessel.radiation import (COUPLINGS, cached_fit_radiation, fit_coupling, passivity_margin,
                                          relative_errors)
from ridecontrol.model.coefficients import motion_impedance


@pytest.fixture(scope="module")
def vessel():
    return load_vessel("wpc86")


@pytest.fixture(autouse=True)
def _private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("RIDECONTROL_CACHE", str(tmp_path))


def _plant_response(plant, encounter_omega):
    """Motion [ξ3, ξ5] per unit force of a LinearPlant at ω_e (e^{−iωt}: d/dt = −iω)."""
    n = plant.n_states
    return np.array([np.linalg.solve(-1j * w * np.eye(n) - plant.a, plant.b_wave)[2:4] for w in encounter_omega])


@pytest.mark.parametrize("speed", [0.0, 14.475, 21.093])
def test_cummins_model_at_a_frequency_equals_frequency_domain_model_with_its_a_and_b(vessel, speed):
    # Identity: the state-space Cummins plant at ω_e has the response [−ω²(M + A(ω)) − iωB(ω) + C]⁻¹ with A(ω), B(ω)
    # those of its radiation system (A∞ − c/ω² + Im K/ω, B∞ + Re K), to rounding (1e-8 relative).
    plant = memory_plant(vessel.at(speed))
    radiation = vessel.at(speed).radiation_model
    we = np.array([0.3, 0.8, 1.7, 4.0])
    a, b = radiation.coefficients(we)
    z = motion_impedance(we, vessel.mass_matrix + a, b + vessel.at(speed).appendage_damping,
                         vessel.stiffness + vessel.at(speed).appendage_stiffness)
    expected = np.linalg.inv(z)
    np.testing.assert_allclose(_plant_response(plant, we), expected, rtol=1e-8, atol=1e-8 * np.abs(expected).max())


@pytest.mark.parametrize("speed", [0.0, 21.093])
def test_cummins_model_reproduces_the_data_response(vessel, speed):
    # With the data's A(ω_e), B(ω_e) the frequency-domain model differs from the plant only by the fit error:
    # max |ΔH| ≤ 3 % of max |H| over the data band.
    omega = np.linspace(*vessel.omega_range, 60)
    at_speed = vessel.at(speed)
    we = at_speed.radiation_data(omega)[0]
    data = at_speed._frequency_dependent_response(omega)
    got = _plant_response(memory_plant(at_speed), we)
    assert np.max(np.abs(got - data)) <= 0.03 * np.max(np.abs(data))


def test_every_coupling_fit_within_3_percent_stable_and_diagonals_passive(vessel):
    # Issue 9 acceptance: every coupling at every speed within 3 % of its peak for A and for B, all poles in the
    # open left half plane with damping ratio ≥ 0.05, B_fit(ω) ≥ 0 over three decades either side of the data on 33 and 55.
    for speed in vessel.hydro["forward_speed"].values:
        we, added, damping = vessel.at(float(speed)).radiation_data()
        model = vessel.at(float(speed)).radiation_model
        for (k, j), fit in zip(COUPLINGS, model.fits):
            err_a, err_b = relative_errors(fit, we, added[:, k, j], damping[:, k, j])
            assert max(err_a, err_b) <= 0.03, (speed, k, j)
            assert np.all(fit.poles.real < 0)
            assert np.all(-fit.poles.real / np.abs(fit.poles) >= 0.05)  # no ringing memory pole
            if k == j:
                assert passivity_margin(fit, we) >= -1e-6


def test_vector_fit_recovers_a_known_rational_system():
    # A system of the fitted form (A∞ = 2, B∞ = 0.5, c = −0.3, two pole pairs) is recovered to 1e-6.
    w = np.geomspace(0.1, 10.0, 80)
    s = 1j * w
    poles = np.array([-0.2 + 1.0j, -0.2 - 1.0j, -1.5 + 3.0j, -1.5 - 3.0j])
    res = np.array([0.4 - 0.1j, 0.4 + 0.1j, 1.0 + 0.5j, 1.0 - 0.5j])
    h = 2.0 * s + 0.5 - 0.3 / s + np.sum(res / (s[:, None] - poles), axis=1)
    b, a = h.real, h.imag / w
    fit = fit_coupling(w, a, b, 4)
    assert max(relative_errors(fit, w, a, b)) < 1e-6
    assert fit.added_mass_inf == pytest.approx(2.0, rel=1e-6)
    assert fit.damping_inf == pytest.approx(0.5, rel=1e-6)
    assert fit.stiffness == pytest.approx(-0.3, rel=1e-6)


def test_retardation_function_is_the_cosine_transform_of_the_fitted_damping(vessel):
    # K(t) = (2/π) ∫ (B(ω) − B∞) cos ωt dω for a causal, stable memory part (the fit's own B, integrated to
    # 100 rad/s where it has decayed like 1/ω²): relative L2 error over 0–20 s below 2 %.
    fit = vessel.at(21.093).radiation_model.fit_of(0, 0)
    t = np.linspace(0.0, 20.0, 81)
    w = np.linspace(1e-4, 100.0, 100001)
    b = fit.coefficients(w)[1] - fit.damping_inf
    k_cos = (2 / np.pi) * np.trapezoid(b[None, :] * np.cos(np.outer(t, w)), w, axis=1)
    k_fit = fit.retardation(t)
    assert np.linalg.norm(k_fit - k_cos) <= 0.02 * np.linalg.norm(k_fit)


def test_radiation_fit_cache_is_keyed_on_the_data(vessel, tmp_path):
    # The second call reads the file of the first (equal fits); changed data give another key (another file).
    we, a, b = vessel.at(21.093).radiation_data()
    first = cached_fit_radiation(we, a, b, 21.093, directory=tmp_path)
    files = sorted(tmp_path.iterdir())
    again = cached_fit_radiation(we, a, b, 21.093, directory=tmp_path)
    assert len(files) == 1 and sorted(tmp_path.iterdir()) == files
    for f1, f2 in zip(first.fits, again.fits):
        np.testing.assert_array_equal(f1.poles, f2.poles)
        np.testing.assert_array_equal(f1.residues, f2.residues)
    cached_fit_radiation(we, a * 1.01, b, 21.093, directory=tmp_path)
    assert len(list(tmp_path.iterdir())) == 2


def test_uncontrolled_memory_plant_is_stable_at_every_speed(vessel):
    # Every stored speed: all eigenvalues of the uncontrolled fluid-memory plant in the open left half plane.
    for speed in vessel.hydro["forward_speed"].values:
        assert memory_plant(vessel.at(float(speed))).is_stable(), speed


def test_foil_in_still_water_at_zero_pitch_gives_the_old_damping(vessel):
    # Still water, ξ5 = 0, ξ5' = 0: the foil lift is −b ξ3' with b = n ½ρ A C_Lα U, as before the relative-inflow
    # law; the pitch stiffness term and the wave term vanish (exact).
    speed = 21.093
    heave_velocity = 0.7
    from ridecontrol.actuators.actuator_set import ActuatorSet

    act = ActuatorSet.default(speed=speed, layout=vessel.actuator_layout, rho=vessel.rho)
    b = foil_heave_damping(speed, act.tfoil.count, act.tfoil.area, act.tfoil.lift.slope(0.0), vessel.rho)
    at_speed = vessel.at(speed)
    force = -at_speed.appendage_damping @ [heave_velocity, 0.0] - at_speed.appendage_stiffness @ [0.0, 0.0]
    x_t = vessel.actuator_layout.tfoil_x
    np.testing.assert_allclose(force, [-b * heave_velocity, x_t * b * heave_velocity], rtol=1e-12)
    np.testing.assert_allclose(vessel.at(speed).appendage_damping, foil_damping_matrix(b, x_t), rtol=1e-12)


def test_orbital_lift_of_a_foil_held_still_in_a_long_wave_follows_the_upward_velocity():
    # A foil held still (no motion) in a long wave (k z, k x → 0) lifts with b times the wave's vertical velocity
    # ∂η/∂t: in e^{−iωt}, F3 = b (−iω) η̂, i.e. a quarter period ahead of the elevation (phase −90°), and the
    # moment is −x F3. At finite k the velocity decays as e^{kz} and lags by k x (wave from ahead).
    b, x, z, g = 5.0e5, 32.0, -4.1, 9.81
    w_long = 1e-3
    f = foil_wave_excitation(np.array([w_long]), b, x, z, g)[0]
    assert f[0] == pytest.approx(b * (-1j * w_long), rel=1e-5)
    assert f[1] == pytest.approx(-x * f[0], rel=1e-12)
    # Time domain: η = cos ωt at the origin, velocity −ω sin ωt; at t = T/4 the water moves down fastest.
    t = np.pi / (2 * w_long)
    assert np.real(f[0] * np.exp(-1j * w_long * t)) == pytest.approx(-b * w_long, rel=1e-5)
    w = 0.8
    k = w**2 / g
    f = foil_wave_excitation(np.array([w]), b, x, z, g)[0]
    assert abs(f[0]) == pytest.approx(b * w * np.exp(k * z), rel=1e-12)
    assert np.angle(f[0] / (-1j * w)) == pytest.approx(-k * x, rel=1e-9)


def test_foil_wave_force_is_part_of_the_vessel_excitation(vessel):
    # VesselAtSpeed.excitation = hull data + foil orbital lift; without foils it is the hull data alone (exact).
    omega = np.array([0.4, 0.8, 1.6])
    bare = replace(vessel, include_foil_damping=False)
    np.testing.assert_allclose(vessel.at(21.093).excitation(omega) - bare.at(21.093).excitation(omega),
                               vessel.at(21.093).appendage_excitation(omega), rtol=1e-12)
    assert np.all(np.abs(vessel.at(21.093).appendage_excitation(omega)[:, 0]) > 0)


def test_speed_between_stored_speeds_is_fitted_within_3_percent(vessel, recwarn):
    # Between stored speeds the coefficients are blended at fixed encounter frequency, which keeps them causal:
    # the fit reproduces the blend within 3 % of each peak, is stable, and raises no fit warning.
    for speed in (5.0, 20.0):
        we, added, damping = vessel.at(speed).radiation_data(within_data=True)
        model = vessel.at(speed).radiation_model
        for (k, j), fit in zip(COUPLINGS, model.fits):
            assert max(relative_errors(fit, we, added[:, k, j], damping[:, k, j])) <= 0.03, (speed, k, j)
        assert memory_plant(vessel.at(speed)).is_stable()
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]
