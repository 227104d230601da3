"""Tests of the μ core below mussv: the Newton steps of the upper bound and the mixed lower bound.

Each test names what it checks and its tolerance; random matrices come from the ``rng``
fixture (seeded from the test id).
"""

from __future__ import annotations

import numpy as np
import pytest

from ridecontrol.robust.mu import mu_upper_bound, mussv, parse_blocks
from ridecontrol.robust.mu._lower import LowerBound, _complex_mu
from ridecontrol.robust.mu._lower_seeds import _retry_mixed
from ridecontrol.robust.mu._scaling import scalar_index, scaled_bound_squared, scaling_layout
from ridecontrol.robust.mu._upper_newton import NewtonObjective, _trust_step, newton_stage, softmax_newton_terms

#: the WPC design's structure: eight real parameters and the 2×2 performance block
WPC_BLOCKS = [[-1, 0]] * 8 + [[2, 2]]


def _crandn(rng: np.random.Generator, *shape: int) -> np.ndarray:
    return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)


def test_mixed_lower_bound_delta_is_in_the_structure_and_destabilising(rng: np.random.Generator) -> None:
    """On random 10×10 matrices with the WPC structure every lower bound comes with a Δ that is
    block diagonal (off-structure norm ≤ 1e-12), real on the real blocks (|Im| ≤ 1e-12·σ̄),
    has σ̄(Δ) = 1/lower (rel. 1e-9) and makes I − MΔ singular: its smallest singular value is
    ≤ 1e-8·(1 + σ̄(M)σ̄(Δ)); and lower ≤ upper (rel. 1e-9)."""
    M = _crandn(rng, 6, 10, 10)
    r = mussv(M, WPC_BLOCKS)
    s = r.structure
    assert np.all(r.lower > 0)
    assert np.all(r.lower <= r.upper * (1 + 1e-9))
    for Mi, low, d in zip(M, r.lower, r.delta):
        sv = np.linalg.svd(d, compute_uv=False)[0]
        assert s.off_structure_norm(d) <= 1e-12 * sv
        for b in s.real_blocks:
            assert np.max(np.abs(d[b.row_slice, b.col_slice].imag)) <= 1e-12 * sv
        assert sv == pytest.approx(1.0 / low, rel=1e-9)
        smin = np.linalg.svd(np.eye(10) - Mi @ d, compute_uv=False)[-1]
        assert smin <= 1e-8 * (1 + np.linalg.norm(Mi, 2) * sv)


@pytest.mark.parametrize("blocks", [WPC_BLOCKS, [[-1, 0], [1, 1], [-1, 0], [3, 3]], [[1, 1]] * 3 + [[2, 2]]])
def test_upper_bound_is_certified_by_its_scalings(rng: np.random.Generator, blocks: list[list[int]]) -> None:
    """The returned bound is β = sqrt(λ_max(H)) of the returned parameters, recomputed from
    them (rel. 1e-12): the trust-region Newton only ever reports an evaluated point. It is
    also ≥ the achieved lower bound (rel. 1e-9), and ≥ ρ(M) (rel. 1e-12) when every block
    is complex (then δI is in the structure)."""
    s = parse_blocks(blocks)
    M = _crandn(rng, 3, s.n, s.m)
    ub = mu_upper_bound(M, s)
    lam = scaled_bound_squared(M, ub.x, scaling_layout(s))
    assert ub.value == pytest.approx(np.sqrt(np.maximum(lam, 0.0)), rel=1e-12)
    r = mussv(M, blocks)
    assert np.all(r.lower <= r.upper * (1 + 1e-9))
    if not s.has_real:
        rho = np.max(np.abs(np.linalg.eigvals(M)), axis=1)
        assert np.all(r.upper >= rho * (1 - 1e-12))


@pytest.mark.parametrize("shape", [(2, 2), (3, 2), (2, 3), (1, 3), (4, 1)])
def test_closed_form_block_norm_equals_svd(rng: np.random.Generator, shape: tuple[int, int]) -> None:
    """σ̄ of a full block with a side ≤ 2 from its Gram matrix equals numpy's SVD (rel. 1e-12),
    also for a rank-one block (second singular value 0)."""
    sub = parse_blocks([[shape[1], shape[0]]])
    F = _crandn(rng, 7, *shape)
    F[0] = np.outer(_crandn(rng, shape[0]), _crandn(rng, shape[1]))
    expected = np.linalg.svd(F, compute_uv=False)[:, 0]
    assert _complex_mu(F, sub) == pytest.approx(expected, rel=1e-12)


def test_trust_region_step_stays_within_its_radius(rng: np.random.Generator) -> None:
    """The trust-region step has norm ≤ radius (rel. 1e-6 slack for the secular iteration),
    is the Newton step −H⁻¹g itself when that fits (rel. 1e-12), and its model decrease
    is positive."""
    F, p = 40, 6
    A = rng.standard_normal((F, p, p))
    ev = np.abs(rng.standard_normal((F, p))) * np.logspace(-6, 2, p)
    Q = np.linalg.qr(A)[0]
    g = rng.standard_normal((F, p))
    gq = np.einsum("fji,fj->fi", Q, g)
    radius = np.full(F, 0.5)
    d, predicted = _trust_step(Q, ev, gq, radius)
    norm = np.linalg.norm(d, axis=1)
    assert np.all(norm <= radius * (1 + 1e-6))
    assert np.all(predicted > 0)
    newton = -np.einsum("fij,fj->fi", Q, gq / ev)
    fits = np.linalg.norm(newton, axis=1) <= radius
    big = np.full(F, 1e30)
    d_free, _ = _trust_step(Q, ev, gq, big)
    np.testing.assert_allclose(d_free, newton, rtol=1e-12, atol=0)
    np.testing.assert_allclose(d[fits], newton[fits], rtol=1e-12, atol=0)


def test_newton_stage_stops_at_a_stationary_point() -> None:
    """At a point of zero gradient (the G parameter of a real scalar acting on a real M, which
    no entry feels) the trust-region model predicts no decrease: the stage must stop after its
    first trial, not spend its iteration cap on zero steps (exact: 1 + 1 recorded evaluations)."""
    calls = []
    f0 = np.array([4.0])

    def value(rows, x):
        return f0[rows].copy(), f0[rows].copy()

    def terms(rows, x):
        return f0[rows].copy(), np.zeros((rows.size, 2)), f0[rows].copy(), np.zeros((rows.size, 2, 2))

    x = newton_stage(NewtonObjective(value, terms), np.array([[0.3, -0.2]]),
                     lambda rows, lam, xs: calls.append(rows.size), max_iter=500, rtol=1e-9, radius0=1.0)
    np.testing.assert_array_equal(x, [[0.3, -0.2]])
    assert len(calls) == 2
    res = mussv(np.array([[2.0]]), [[-1, 0]])   # real 1×1: μ = |m| (its only δ is 1/m)
    assert float(res.upper) == pytest.approx(2.0, rel=1e-9) and float(res.lower) == pytest.approx(2.0, rel=1e-9)


@pytest.mark.parametrize("blocks,shape", [(WPC_BLOCKS, (10, 10)),
                                          ([[-1, 0], [2, 3], [1, 1], [-1, 0], [2, 2]], (8, 7))])
@pytest.mark.parametrize("t_rel", [3.0, 30.0, 300.0])
def test_newton_gradient_and_hessian_match_finite_differences(
        rng: np.random.Generator, blocks: list[list[int]], shape: tuple[int, int], t_rel: float) -> None:
    """The soft-max f = log Σ exp(t λ_i(H))/t of the scalar-D path: its gradient equals the
    central difference of f, and its Hessian the central difference of the gradient (step
    1e-5, both to 1e-5 of their largest entry), at a mild sharpness (every eigenvalue in the
    Hessian) and a sharp one (only the eigenvalues of soft-max weight ≥ 1e-14 kept)."""
    F = 6
    M = _crandn(rng, F, *shape)
    si = scalar_index(scaling_layout(parse_blocks(blocks)))
    p = si.n_blocks - 1 + si.g_rows.size
    x = 0.3 * rng.standard_normal((F, p))
    g_scale = np.ones(F)
    lam_max = np.linalg.eigvalsh(np.conj(np.swapaxes(M, 1, 2)) @ M)[:, -1]
    t = t_rel / lam_max
    f, grad, _, hess = softmax_newton_terms(M, x, si, t, g_scale)
    h = 1e-5
    fd_grad = np.empty_like(grad)
    fd_hess = np.empty_like(hess)
    for k in range(p):
        e = np.zeros(p)
        e[k] = h
        fp, gp, _, _ = softmax_newton_terms(M, x + e, si, t, g_scale)
        fm, gm, _, _ = softmax_newton_terms(M, x - e, si, t, g_scale)
        fd_grad[:, k] = (fp - fm) / (2 * h)
        fd_hess[:, :, k] = (gp - gm) / (2 * h)
    scale_g = np.abs(grad).max(axis=1, keepdims=True)
    scale_h = np.abs(hess).max(axis=(1, 2), keepdims=True)
    assert np.all(np.abs(grad - fd_grad) <= 1e-5 * scale_g)
    assert np.all(np.abs(hess - fd_hess) <= 1e-5 * scale_h)


def test_random_start_retry_only_raises_the_mixed_lower_bound(rng: np.random.Generator) -> None:
    """The retry from seeded random starts (matrices with lower < 0.9·upper) returns, per
    matrix, a bound ≥ the first search's, and every Δ it returns still makes I − MΔ
    singular (smallest singular value ≤ 1e-8·(1 + σ̄(M)σ̄(Δ))) with σ̄(Δ) = 1/lower (rel. 1e-9)."""
    M = _crandn(rng, 30, 10, 10)
    s = parse_blocks(WPC_BLOCKS)
    first = mussv(M, WPC_BLOCKS)
    weak = LowerBound(first.lower * 0.5, first.delta / 0.5)   # force every matrix below 0.9·upper
    lb = _retry_mixed(M, s, first.upper, weak)
    assert np.all(lb.value >= weak.value)
    norm = np.linalg.svd(lb.delta, compute_uv=False)[:, 0]
    np.testing.assert_allclose(norm * lb.value, 1.0, rtol=1e-9)
    resid = np.linalg.svd(np.eye(10) - M @ lb.delta, compute_uv=False)[:, -1]
    scale = 1 + np.linalg.svd(M, compute_uv=False)[:, 0] * norm
    assert np.all(resid <= 1e-8 * scale)
