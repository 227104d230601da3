"""Tests of the all-complex fast path of the μ upper bound (ridecontrol.robust.mu._upper_complex).

For structures of complex full blocks and complex 1×1 scalars the bound is
``min_x σ₁(diag(e^{x_L}) M diag(e^{−x_R}))``; the fast path computes it without the
soft-max continuation. Checked here: its derivatives against central differences
(first- and second-order eigenvalue perturbation), the 1-D minimiser on convex
functions with known minimisers, and that ``mussv``'s bound on all-complex structures
equals the general soft-max path's bound to 1e-8 relative, is certified by its own
scalings, and lies above the lower bound.
"""

from __future__ import annotations

import numpy as np
import pytest

from ridecontrol.robust.mu import mussv, parse_blocks
from ridecontrol.robust.mu._optimise import minimise_convex
from ridecontrol.robust.mu._scaling import scalar_index, scaled_bound_squared, scaling_layout
from ridecontrol.robust.mu._upper import SHARPNESS, _softmax_params, _start_point
from ridecontrol.robust.mu._upper_complex import sigma_max, sigma_terms

#: all-complex structures: one free scale (1-D minimiser) and two or three (Newton)
STRUCTURES = [[[2, 2], [2, 2]], [[3, 2], [1, 1]], [[1, 1], [1, 1], [2, 2]],
              [[1, 1], [2, 3], [1, 1], [1, 2]]]


def _crandn(rng: np.random.Generator, *shape: int) -> np.ndarray:
    return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)


def _general_bound(M: np.ndarray, blocks: list) -> np.ndarray:
    """The soft-max continuation's bound (the path every structure had before the fast path)."""
    s = parse_blocks(blocks)
    layout = scaling_layout(s)
    x, lam0 = _start_point(M, layout, None)
    x = _softmax_params(M, layout, x, lam0, 600, 60, SHARPNESS)
    return np.sqrt(scaled_bound_squared(M, x, layout))


@pytest.mark.parametrize("blocks", STRUCTURES[1:], ids=str)
def test_sigma_derivatives_match_central_differences(rng: np.random.Generator, blocks: list) -> None:
    """∂σ₁ = 2σ₁ℓ_b,1 and ∂²σ₁ = 4σ₁ Σ c_j Re(ℓ_b,j ℓ̄_c,j) against differences (h = 1e-5).

    Central differences have O(h²) ≈ 1e-10 truncation and ~1e-11 rounding error; the
    tolerance 1e-7 (relative to 1 + |value|) leaves a margin while catching any wrong
    term (those are O(1)).
    """
    s = parse_blocks(blocks)
    si = scalar_index(scaling_layout(s))
    M = _crandn(rng, 40, s.n, s.m)
    p = si.n_blocks - 1
    x = 0.5 * rng.standard_normal((40, p))
    _, grad, hess, _ = sigma_terms(M, x, si)
    h = 1e-5
    for k in range(p):
        e = np.zeros(p)
        e[k] = h
        g_fd = (sigma_max(M, x + e, si) - sigma_max(M, x - e, si)) / (2 * h)
        np.testing.assert_allclose(grad[:, k], g_fd, rtol=0, atol=1e-7 * (1 + np.abs(g_fd).max()))
        h_fd = (sigma_terms(M, x + e, si)[1] - sigma_terms(M, x - e, si)[1]) / (2 * h)
        np.testing.assert_allclose(hess[:, :, k], h_fd, rtol=0, atol=1e-6 * (1 + np.abs(h_fd).max()))


def test_minimise_convex_finds_kinks_and_smooth_minima() -> None:
    """Convex f with known argmin 0.3: a quadratic, a kink between two smooth branches, exp branches.

    The returned point must be within 1e-7 of 0.3 and its value within 1e-12 of the minimum.
    """
    def quad(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (t - 0.3) ** 2 + 1.0, 2.0 * (t - 0.3)

    def kink(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        f = np.maximum(t - 0.3, -2.0 * (t - 0.3)) + 1.0 + 0.1 * (t - 0.3) ** 2
        return f, np.where(t > 0.3, 1.0, -2.0) + 0.2 * (t - 0.3)

    def exps(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b = np.exp(t - 0.3), np.exp(-2.0 * (t - 0.3))
        return np.maximum(a, b), np.where(a >= b, a, -2.0 * b)

    for fun in (quad, kink, exps):
        def oracle(rows: np.ndarray, t: np.ndarray, fun=fun) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            f, s = fun(t)
            return f, s, np.zeros((rows.size, 0))

        br = minimise_convex(oracle, np.array([0.0, 3.0, -7.0, 0.3]))
        assert np.all(br.converged)
        np.testing.assert_allclose(br.t, 0.3, atol=1e-7)
        np.testing.assert_allclose(br.f, 1.0, rtol=1e-12)


@pytest.mark.parametrize("blocks", STRUCTURES, ids=str)
@pytest.mark.parametrize("kind", ["complex", "real"])
def test_fast_bound_equals_general_bound(rng: np.random.Generator, blocks: list, kind: str) -> None:
    """mussv's all-complex bound = the soft-max path's bound to 1e-8 relative (1e-7 on real matrices), certified.

    Real matrices are included because their σ₁ is often double at the optimum (a kink), where the
    fast path takes a double σ̄ as reached at a relative gap of 1e-7 (robust.mu._upper): the two
    bounds agree to that gap there.
    The certificate: σ̄(D M D⁻¹) ≤ β (1 + 1e-12) with mussv's own D; and β ≥ lower bound.
    """
    s = parse_blocks(blocks)
    M = _crandn(rng, 60, s.n, s.m) if kind == "complex" else rng.standard_normal((60, s.n, s.m)) + 0j
    r = mussv(M, blocks)
    general = _general_bound(M, blocks)
    np.testing.assert_allclose(r.upper, general, rtol=1e-8 if kind == "complex" else 1e-7)
    scaled = r.D @ M @ np.linalg.inv(r.Dr)
    assert np.all(np.linalg.svd(scaled, compute_uv=False)[:, 0] <= r.upper * (1 + 1e-12))
    assert np.all(r.lower <= r.upper * (1 + 1e-9))


def test_decoupled_and_zero_matrices() -> None:
    """Block-triangular M (μ = max of the diagonal blocks' σ̄) and M = 0 (μ = 0), to 1e-8."""
    rng = np.random.default_rng(3)
    blocks = [[2, 2], [2, 2]]
    M = _crandn(rng, 5, 4, 4)
    M[:, 2:, :2] = 0.0
    mu = np.maximum(np.linalg.svd(M[:, :2, :2], compute_uv=False)[:, 0],
                    np.linalg.svd(M[:, 2:, 2:], compute_uv=False)[:, 0])
    np.testing.assert_allclose(mussv(M, blocks).upper, mu, rtol=1e-8)
    assert float(mussv(np.zeros((4, 4)), blocks).upper) == 0.0
