"""Tests of the LFT of the uncertain heave/pitch plant (issue 4 item 1)."""

from __future__ import annotations

import numpy as np
import pytest

from ridecontrol.errors import InputError
from ridecontrol.uncertainty import COEFFICIENT_NAMES, parameter_box, uncertain_plant
from ridecontrol.model.coefficients import HeavePitchCoefficients, frequency_response, state_space_matrices


def random_coefficients(seed: int) -> HeavePitchCoefficients:
    """Random but physical coefficients: positive inertia, damping and stiffness of ship size,
    with non-symmetric coupling terms (forward speed makes A35 ≠ A53, B35 ≠ B53)."""
    rng = np.random.default_rng(seed)
    mass = rng.uniform(2e5, 2e6)
    inertia = mass * (rng.uniform(0.22, 0.3) * rng.uniform(40, 120)) ** 2
    scale = np.array([[1.0, np.sqrt(inertia / mass)], [np.sqrt(inertia / mass), inertia / mass]])
    added = scale * mass * np.array([[rng.uniform(0.5, 1.5), rng.uniform(-0.2, 0.2)],
                                     [rng.uniform(-0.2, 0.2), rng.uniform(0.5, 1.5)]])
    damping = scale * mass * np.array([[rng.uniform(0.3, 1.5), rng.uniform(-0.5, 0.5)],
                                       [rng.uniform(-0.5, 0.5), rng.uniform(0.3, 1.5)]])
    stiffness = scale * mass * np.array([[rng.uniform(1, 3), rng.uniform(-0.3, 0.3)],
                                         [rng.uniform(-0.3, 0.3), rng.uniform(1, 3)]])
    return HeavePitchCoefficients(np.diag([mass, inertia]), added, damping, stiffness,
                                  encounter_omega=1.5, speed=21.09)


@pytest.mark.parametrize("seed", range(5))
def test_lft_equals_directly_perturbed_model(seed: int) -> None:
    """F_u(P, diag δ) must equal paper eq. 5 built from the perturbed coefficients X⁰(1 + p δ)
    for random δ in the box: the LFT is exact (not a linearisation), so A and B agree to
    rounding, relative 1e-10 of the matrix norm."""
    coeffs = random_coefficients(seed)
    rng = np.random.default_rng(100 + seed)
    p = rng.uniform(0.05, 0.4, size=8)
    box = parameter_box(coeffs, p)
    plant = uncertain_plant(box)
    for delta in box.sample(20, seed=seed):
        a_lft, b_lft, c_lft, d_lft = plant.close(delta)
        a_dir, b_wave, b_ctrl = state_space_matrices(box.coefficients(delta))
        np.testing.assert_allclose(a_lft, a_dir, rtol=0, atol=1e-10 * np.linalg.norm(a_dir))
        np.testing.assert_allclose(b_lft, np.hstack([b_wave, b_ctrl]), rtol=0,
                                   atol=1e-10 * np.linalg.norm(b_ctrl))
        np.testing.assert_allclose(c_lft, np.hstack([np.zeros((2, 2)), np.eye(2)]), atol=1e-14)
        np.testing.assert_allclose(d_lft, 0.0, atol=1e-14)


def test_lft_frequency_response_matches_direct_model() -> None:
    """The closed LFT's transfer function C(jωI − A)⁻¹B from the wave force must equal the
    perturbed model's H = [−ω²A1 − iωB1 + C1]⁻¹ (Capytaine e^{−iωt} convention, so the
    state-space response at s = −iω), relative 1e-9, at a vertex and a random point."""
    coeffs = random_coefficients(7)
    box = parameter_box(coeffs, 0.2)
    plant = uncertain_plant(box)
    omega = np.linspace(0.2, 4.0, 9)
    for delta in (np.ones(8), -np.ones(8), box.sample(1, seed=3)[0]):
        a, b, c, _ = plant.close(delta)
        h_direct = frequency_response(box.coefficients(delta), omega)
        for w, h in zip(omega, h_direct):
            h_ss = c @ np.linalg.solve(-1j * w * np.eye(4) - a, b[:, :2])
            np.testing.assert_allclose(h_ss, h, rtol=1e-9, atol=1e-9 * np.abs(h).max())


def test_zero_delta_is_nominal() -> None:
    """Limit case δ = 0: F_u(P, 0) = P22 is the nominal model, exactly."""
    coeffs = random_coefficients(1)
    plant = uncertain_plant(parameter_box(coeffs, 0.2))
    a, b, _, _ = plant.close(np.zeros(8))
    a0, bw, _ = state_space_matrices(coeffs)
    np.testing.assert_allclose(a, a0, rtol=1e-14, atol=0)
    np.testing.assert_allclose(b[:, :2], bw, rtol=1e-14, atol=0)


def test_box_vertices_and_samples() -> None:
    """2⁸ = 256 distinct vertices with entries ±1; seeded samples inside [−1, 1] and reproducible."""
    box = parameter_box(random_coefficients(2), 0.2)
    v = box.vertices()
    assert v.shape == (256, 8) and set(np.unique(v)) == {-1.0, 1.0}
    assert len({tuple(r) for r in v}) == 256
    s1, s2 = box.sample(50, seed=9), box.sample(50, seed=9)
    np.testing.assert_array_equal(s1, s2)
    assert np.all(np.abs(s1) <= 1.0)
    assert box.blocks == [[-1, 0]] * 8
    assert box.names == COEFFICIENT_NAMES


def test_perturbed_coefficient_values() -> None:
    """X_i(δ) = X_i⁰(1 + p_i δ_i): δ = e_i moves only coefficient i, by the factor 1 + p_i (exact)."""
    coeffs = random_coefficients(4)
    box = parameter_box(coeffs, np.linspace(0.1, 0.45, 8))
    for i in range(8):
        delta = np.zeros(8)
        delta[i] = 1.0
        pert = parameter_box(box.coefficients(delta), 0.0).nominal_values
        expected = box.nominal_values.copy()
        expected[i] *= 1.0 + box.relative[i]
        np.testing.assert_allclose(pert, expected, rtol=1e-15)


@pytest.mark.parametrize("bad", [-0.1, 1.0, float("nan"), [0.2] * 7])
def test_bad_uncertainty_rejected(bad) -> None:
    """Relative perturbations outside [0, 1) (or of the wrong length) are rejected with InputError."""
    with pytest.raises(InputError, match="uncertainty"):
        parameter_box(random_coefficients(0), bad)
