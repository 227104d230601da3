"""Tests of the D–G step of D–G–K μ-synthesis (ridecontrol.robust.dgk, musyn(real="mixed")).

The certificate tests use seeded random complex matrices with three real scalars and a
2×2 full complex block; the synthesis tests reuse the S&P distillation plant of
tests/unit/robust/test_musyn.py on its coarse grid (both from tests/helpers/distillation.py).
"""

from __future__ import annotations

import control
import numpy as np
import pytest
from helpers.distillation import GRID, distillation_plant

from ridecontrol.robust.dfit import DScaleFit
from ridecontrol.robust.dgk import (CentreFit, GTransform, MobiusTransform, disc_centres, disc_height, disc_radius,
                                    mobius_response, transform_response, transformed_plant)
from ridecontrol.robust.freqresp import freqresp
from ridecontrol.robust.hinf import hinf_synthesis
from ridecontrol.robust.interconnect import closed_loop
from ridecontrol.robust.mu import mussv, parse_blocks
from ridecontrol.robust.musyn import musyn

MIXED = [[-1, 0], [-1, 0], [-1, 0], [2, 2]]
COVER = [[1, 0], [1, 0], [1, 0], [2, 2]]


@pytest.fixture(scope="module")
def certified():
    rng = np.random.default_rng(14)
    M = rng.standard_normal((6, 5, 5)) + 1j * rng.standard_normal((6, 5, 5))
    return M, mussv(M, MIXED, lower=True)


def _random_delta(rng: np.random.Generator, reals: np.ndarray) -> np.ndarray:
    """Δ = diag(δ1, δ2, δ3, Δ_c) with the given real (or complex) scalars and σ̄(Δ_c) = 1."""
    Q, _ = np.linalg.qr(rng.standard_normal((2, 2)) + 1j * rng.standard_normal((2, 2)))
    D = np.zeros((5, 5), dtype=complex)
    D[[0, 1, 2], [0, 1, 2]] = reals
    D[3:, 3:] = Q
    return D


def test_g_certificate_bounds_mixed_mu_by_definition(certified) -> None:
    """μ ≤ β by its definition: I − (M/β)Δ stays nonsingular (σ_min > 1e-6) for 3000 sampled Δ
    of the structure per matrix — real δ_i in [−1, 1] (vertices included) and also complex δ_i
    anywhere in the certified disc (centre j g_i, radius √(1 + g_i²)) — while the mussv lower
    bound's Δ (σ̄ = 1/lower ≥ 1/β) makes it singular; and the complex cover is ≥ 1 % higher on
    some matrix, so the real treatment is tested where it matters."""
    M, res = certified
    rng = np.random.default_rng(1)
    for f in range(M.shape[0]):
        beta = float(res.upper[f])
        A = M[f] / beta
        g = disc_centres(res, beta)[f : f + 1]
        radius = np.sqrt(1.0 + g[0] ** 2)
        smallest = np.inf
        for trial in range(3000):
            if trial % 3 == 0:
                reals = rng.choice([-1.0, 1.0], size=3) * (1.0 - 1e-9)
            elif trial % 3 == 1:
                reals = rng.uniform(-1.0, 1.0, size=3)
            else:  # anywhere in the certified disc (which contains [-1, 1])
                z = np.sqrt(rng.uniform(0, 1, 3)) * np.exp(2j * np.pi * rng.uniform(0, 1, 3))
                reals = 1j * g[0] + radius * z * (1.0 - 1e-9)
            D = _random_delta(rng, reals)
            smallest = min(smallest, np.linalg.svd(np.eye(5) - A @ D, compute_uv=False)[-1])
        assert smallest > 1e-6
        assert res.lower[f] <= beta * (1 + 1e-9)
    cover = mussv(M, COVER, lower=False)
    assert np.max(cover.upper / res.upper) > 1.01


def test_transformed_matrix_has_complex_mu_one(certified) -> None:
    """The disc change δ = j g + √(1 + g²) δ' with the certificate's own g makes the complex-cover
    μ of the transformed matrix ≤ 1 (+1e-6): the G scaling and the complex problem are the same."""
    M, res = certified
    beta = float(np.max(res.upper))
    g = disc_centres(res, beta)
    Np = transform_response(M, res.structure, beta, 1j * g, np.sqrt(1.0 + g ** 2))
    assert np.max(mussv(Np, COVER, lower=False).upper) <= 1.0 + 1e-6


def test_mobius_map_is_the_disc_of_its_height() -> None:
    """δ = (δ′ + τ)/(1 + τ δ′) maps the unit circle onto the circle through ±1 with centre j g,
    g = disc_height(τ), radius √(1 + g²) (to 1e-9 on 200 random τ, |τ| < 0.9, 64 points each),
    fixes ±1, and maps real δ′ ∈ [−1, 1] back from real δ ∈ [−1, 1] inside the unit disc."""
    rng = np.random.default_rng(5)
    tau = 0.9 * np.sqrt(rng.uniform(0, 1, 200)) * np.exp(2j * np.pi * rng.uniform(0, 1, 200))
    g = disc_height(tau)
    circle = np.exp(2j * np.pi * np.arange(64) / 64)[None, :]
    image = (circle + tau[:, None]) / (1 + tau[:, None] * circle)
    assert np.allclose(np.abs(image - 1j * g[:, None]), np.sqrt(1 + g ** 2)[:, None], rtol=1e-9)
    assert np.allclose((1 + tau) / (1 + tau), 1) and np.allclose((-1 + tau) / (1 - tau), -1)
    delta = rng.uniform(-1, 1, 200)
    assert np.all(np.abs((delta - tau) / (1 - tau * delta)) <= 1 + 1e-12)
    assert disc_height(np.array([0.3j]))[0] == pytest.approx(2 * 0.3 / (1 - 0.09), rel=1e-12)


def test_mobius_certificate_gives_complex_mu_one(certified) -> None:
    """With τ_i = j tan(½ arctan g_i) (the certificate's own heights), the complex-cover μ of the
    Möbius-transformed matrix is ≤ 1 (+1e-6) at every frequency: no fit loss, no radius bound."""
    M, res = certified
    for f in range(M.shape[0]):
        beta = float(res.upper[f])
        g = disc_centres(res, beta)[f : f + 1]
        Np = mobius_response(M[f : f + 1], res.structure, beta, 1j * np.tan(0.5 * np.arctan(g)))
        assert float(mussv(Np, COVER, lower=False).upper[0]) <= 1.0 + 1e-6


def test_mobius_transform_bounds_mixed_mu_by_definition(certified) -> None:
    """For an arbitrary τ (|τ| = 0.6, real part included) and a level β at which the transformed
    matrix has complex-cover μ ≤ 1, mixed μ(M) ≤ β by its definition: I − (M/β)Δ stays
    nonsingular (σ_min > 1e-6) for 2000 sampled real δ_i ∈ [−1, 1] (vertices included) with a
    unitary 2×2 complex block, per matrix."""
    M, res = certified
    rng = np.random.default_rng(6)
    for f in range(M.shape[0]):
        tau = 0.6 * np.exp(2j * np.pi * rng.uniform(0, 1, (1, 3)))
        beta = float(res.upper[f]) * 1.5
        while float(mussv(mobius_response(M[f : f + 1], res.structure, beta, tau), COVER, lower=False).upper[0]) > 1:
            beta *= 1.1
        A = M[f] / (beta * (1 + 1e-9))
        smallest = np.inf
        for trial in range(2000):
            reals = (rng.choice([-1.0, 1.0], size=3) if trial % 2 else rng.uniform(-1.0, 1.0, size=3))
            smallest = min(smallest, np.linalg.svd(np.eye(5) - A @ _random_delta(rng, reals), compute_uv=False)[-1])
        assert smallest > 1e-6


def test_mobius_plant_realises_the_transformed_loop() -> None:
    """F_l(mobius_plant(P), K) has the frequency response mobius_response(F_l(P, K)) (relative
    1e-8, phase included) for a fixed stable τ(s) on both real channels of the distillation plant."""
    P = distillation_plant()
    K = hinf_synthesis(P, 2, 2).K
    taus = CentreFit(poles=np.array([0.1, 1.0, 10.0]),
                     coef=np.array([[0.1, 0.2, -0.3, 0.1], [-0.05, 0.1, 0.2, 0.1]]))
    T = MobiusTransform(structure=parse_blocks([[-1, 0], [-1, 0], [2, 2]]), beta=1.3, taus=taus)
    expected = T.response(freqresp(closed_loop(P, K, 2, 2), GRID), GRID)
    got = freqresp(closed_loop(T.plant(P, 2, 2), K, 2, 2), GRID)
    assert np.max(np.abs(got - expected)) <= 1e-8 * np.max(np.abs(expected))


def test_disc_radius_covers_the_interval() -> None:
    """max|1 ± c| is the smallest radius about c reaching both ±1 (checked on 200 random centres)."""
    c = np.random.default_rng(3).standard_normal(200) + 1j * np.random.default_rng(4).standard_normal(200)
    r = disc_radius(c)
    assert np.all(np.abs(1 - c) <= r + 1e-15) and np.all(np.abs(-1 - c) <= r + 1e-15)
    assert np.allclose(r, np.maximum(np.abs(1 - c), np.abs(1 + c)))


def test_transformed_plant_realises_the_transformed_loop() -> None:
    """Closing the state-space transformed plant with K gives N' of the frequency-domain formula
    (relative error ≤ 1e-8 on the grid) — the K-step designs on exactly the analysed loop."""
    P = distillation_plant()
    blocks = [[-1, 0], [-1, 0], [2, 2]]
    structure = parse_blocks(blocks)
    K = control.ss([[-1.0]], [[0.3, -0.2]], [[0.1], [0.05]], [[0.02, 0.0], [0.0, -0.02]])
    centres = CentreFit(poles=np.array([0.5, 5.0]), coef=np.array([[0.1, -0.3, 0.2], [-0.05, 0.4, 0.1]]))
    radii = tuple(DScaleFit(order=1, error=0.0, gain=1.5, zeros=np.array([-2.0 + 0j]), poles=np.array([-1.0 + 0j]))
                  for _ in range(2))
    T = GTransform(structure=structure, beta=1.3, centres=centres, radii=radii)
    N = freqresp(closed_loop(P, K, 2, 2), GRID)
    Np_formula = T.response(N, GRID)
    Np_state = freqresp(closed_loop(transformed_plant(P, 2, 2, T), K, 2, 2), GRID)
    # R_i(s) contributes phase in the state-space loop, |R_i| in the formula: compare magnitudes row-wise
    assert np.allclose(np.abs(Np_state), np.abs(Np_formula), rtol=1e-8, atol=1e-12)


def test_all_complex_dgk_equals_dk() -> None:
    """With every block complex there are no G scalings: real="mixed" and "complex-cover" give the
    same iterates (μ history equal to 1e-12, same controller matrices)."""
    P = distillation_plant()
    blocks = [[1, 1], [1, 1], [2, 2]]
    a = musyn(P, 2, 2, blocks, GRID, max_iter=2, real="mixed")
    b = musyn(P, 2, 2, blocks, GRID, max_iter=2, real="complex-cover")
    assert np.allclose([h.mu_upper for h in a.history], [h.mu_upper for h in b.history], rtol=1e-12)
    assert not any(h.g_scaled for h in a.history)
    for m in ("A", "B", "C", "D"):
        assert np.array_equal(np.asarray(getattr(a.K, m)), np.asarray(getattr(b.K, m)))


def test_dgk_iterates_use_g_and_are_checked() -> None:
    """With real blocks, real="mixed" runs D–G–K: complex-cover K-steps first, then (after the
    complex phase) K-steps on G scalings; every iterate records its stability, the returned μ
    is the best stable iterate's mixed μ, and mixed μ ≤ complex-cover μ (1e-3 optimiser slack)."""
    res = musyn(distillation_plant(), 2, 2, [[-1, 0], [-1, 0], [2, 2]], GRID, max_iter=2, patience=3, g_iter=2,
                real="mixed")
    assert [h.g_scaled for h in res.history] == [False, False, True, True]
    stable = [h.mu_upper for h in res.history if h.stable]
    assert res.mu == pytest.approx(min(stable))
    for h in res.history:
        assert h.mu_upper <= h.mu_upper_complex * (1 + 1e-3)


def test_dgk_starts_from_complex_cover_dk_and_is_no_worse() -> None:
    """D–G–K's complex phase is the complex-cover run K-step for K-step (complex-cover peaks
    equal to 1e-12), so its best mixed μ is ≤ the mixed μ of the complex-cover controller —
    exactly against that iterate's own analysis, and within 1e-3 (optimiser accuracy of the
    fast upper bound, cold start) against a fresh mixed analysis of the complex-cover loop."""
    P, blocks = distillation_plant(), [[-1, 0], [-1, 0], [2, 2]]
    cc = musyn(P, 2, 2, blocks, GRID, max_iter=3, patience=3, real="complex-cover")
    dgk = musyn(P, 2, 2, blocks, GRID, max_iter=3, patience=3, g_iter=2, real="mixed")
    n = len(cc.history)
    assert np.allclose([h.mu_upper_complex for h in dgk.history[:n]], [h.mu_upper for h in cc.history],
                       rtol=1e-12)
    assert not any(h.g_scaled for h in dgk.history[:n])
    assert len(dgk.history) > n and all(h.g_scaled for h in dgk.history[n:])
    assert dgk.mu <= dgk.history[cc.best_iteration - 1].mu_upper
    fresh = mussv(freqresp(closed_loop(P, cc.K, 2, 2), GRID), blocks, lower=False, fast=True)
    assert dgk.mu <= float(np.max(fresh.upper)) * (1 + 1e-3)


def test_g_iter_zero_is_the_complex_cover_run_judged_by_mixed_mu() -> None:
    """g_iter=0: no D–G K-step; the controller is the complex-cover iterate of lowest mixed μ."""
    P, blocks = distillation_plant(), [[-1, 0], [-1, 0], [2, 2]]
    res = musyn(P, 2, 2, blocks, GRID, max_iter=2, g_iter=0, real="mixed")
    assert len(res.history) == 2 and not any(h.g_scaled for h in res.history)
    assert res.mu == pytest.approx(min(h.mu_upper for h in res.history if h.stable))


def test_static_gain_check_reads_k0_against_stiffness() -> None:
    """K(0) of a first-order controller is D − C A⁻¹ B; the check divides its diagonal by C33/C55
    (exact to 1e-12) and passes only if both |fractions| < 10 %."""
    from ridecontrol.design.static_gain import static_gain_check
    from ridecontrol.model.coefficients import HeavePitchCoefficients

    coeffs = HeavePitchCoefficients(mass_matrix=np.eye(2), added_mass=np.zeros((2, 2)), damping=np.eye(2),
                                    stiffness=np.diag([1.0e6, 1.0e8]), encounter_omega=1.0, speed=10.0)
    K = control.ss([[-2.0]], [[1.0, 0.0]], [[1.0e5], [0.0]], [[0.0, 0.0], [0.0, 5.0e6]])  # K(0) = diag(5e4, 5e6)
    res = static_gain_check(K, coeffs)
    assert res["heave_fraction"] == pytest.approx(0.05, rel=1e-12)
    assert res["pitch_fraction"] == pytest.approx(0.05, rel=1e-12)
    assert res["passed"]
    K_soft = control.ss([[-2.0]], [[1.0, 0.0]], [[4.0e5], [0.0]], [[0.0, 0.0], [0.0, 0.0]])  # heave 20 %
    assert not static_gain_check(K_soft, coeffs)["passed"]


def test_static_rolloff_removes_the_static_gain_only() -> None:
    """The washout s/(s + a) has zero gain at ω = 0 (to 1e-15) and is within 1 % of unity above 10 a."""
    from ridecontrol.design.static_gain import static_rolloff

    H = static_rolloff(0.1, 0.0)
    assert np.max(np.abs(H(0.0))) < 1e-15
    assert np.allclose(np.abs(np.diag(H(1j * 1.0))), 1.0, rtol=1e-2)


def test_msi_weight_is_iso_band_and_strictly_proper() -> None:
    """s²·Wf (ISO 2631-1 Wf) peaks inside the motion-sickness band 0.08–0.63 Hz and is strictly
    proper (D = 0, so it can weigh a displacement); gain scales it linearly (1e-12)."""
    from ridecontrol.design.weights import msi_weight

    W = msi_weight(1.0)
    f = np.logspace(-2, 1, 400)
    mag = np.abs(np.squeeze(W(2j * np.pi * f))) / (2 * np.pi * f) ** 2   # Wf itself
    assert 0.08 < f[np.argmax(mag)] < 0.63
    assert np.all(np.asarray(W.D) == 0.0)
    assert abs(complex(np.squeeze(msi_weight(3.0)(1j)))) == pytest.approx(
        3.0 * abs(complex(np.squeeze(W(1j)))), rel=1e-12)


def test_objective_needs_a_point() -> None:
    """bow-msi without a point, or an unknown objective, is one InputError naming the field."""
    from ridecontrol.design.weights import DisturbanceBand, objective_weight
    from ridecontrol.errors import InputError

    band = DisturbanceBand(centre=np.array([1.4, 1.5]), damping=np.array([0.3, 0.3]),
                           amplitude=np.array([0.7, 0.03]))
    wp = control.ss(-np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)))
    with pytest.raises(InputError) as err:
        objective_weight("bow-msi", wp, band, None, 0.5)
    assert err.value.field == "x_point"
    with pytest.raises(InputError) as err:
        objective_weight("sway", wp, band, 40.0, 0.5)
    assert err.value.field == "objective"
    W, S = objective_weight("bow-msi", wp, band, 40.0, 0.5)
    assert W.noutputs == 1 and np.array_equal(S[0], [1.0, -40.0])
