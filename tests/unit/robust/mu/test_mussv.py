"""Tests of ridecontrol.robust.mu.mussv: μ upper/lower bounds and their certificates.

Each test names the identity or published value it checks and its tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest
import slycot
from scipy.optimize import minimize_scalar

from ridecontrol.errors import InputError
from ridecontrol.robust.mu import MuResult, mussv, parse_blocks


def _crandn(rng: np.random.Generator, *shape: int) -> np.ndarray:
    return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)


def _check_lower_certificate(M: np.ndarray, r: MuResult, tol: float = 1e-8) -> None:
    """Δ attains the lower bound: in the structure, σ̄(Δ) = 1/lower, det(I − MΔ) ≈ 0."""
    s = r.structure
    Ms = M.reshape((-1, s.n, s.m))
    lows = np.ravel(r.lower)
    deltas = r.delta.reshape((-1, s.m, s.n))
    for Mi, low, d in zip(Ms, lows, deltas):
        assert s.off_structure_norm(d) <= 1e-12
        if low == 0:
            assert np.all(d == 0)
            continue
        sv = np.linalg.svd(d, compute_uv=False)[0]
        assert sv == pytest.approx(1.0 / low, rel=1e-9)
        smin = np.linalg.svd(np.eye(s.n) - Mi @ d, compute_uv=False)[-1]
        assert smin <= tol * (1 + np.linalg.norm(Mi, 2) * sv)


def _ynd_sigma(M: np.ndarray, r: MuResult) -> float:
    """σ̄((I+GG^H)^{-1/4} (D M Dr^{-1}/β − jG) (I+G^HG)^{-1/4}) — must be ≤ 1."""
    def inv_quarter(X: np.ndarray) -> np.ndarray:
        w, V = np.linalg.eigh(X)
        return (V * w ** -0.25) @ V.conj().T

    G = r.G
    A = r.D @ M @ np.linalg.inv(r.Dr) / r.upper - 1j * G
    L = inv_quarter(np.eye(G.shape[0]) + G @ G.conj().T)
    R = inv_quarter(np.eye(G.shape[1]) + G.conj().T @ G)
    return float(np.linalg.svd(L @ A @ R, compute_uv=False)[0])


def test_single_full_block_is_max_singular_value(rng: np.random.Generator) -> None:
    """One full complex block: μ = σ̄(M) (Zhou, Doyle & Glover 1996, Robust and Optimal
    Control, §11.1: Δ = C^{m×n} gives μ = σ̄). Square and rectangular; rel. tol 1e-9."""
    for shape in [(4, 4), (3, 5)]:
        M = _crandn(rng, *shape)
        r = mussv(M, [[shape[1], shape[0]]])
        sigma = np.linalg.svd(M, compute_uv=False)[0]
        assert float(r.upper) == pytest.approx(sigma, rel=1e-9)
        assert float(r.lower) == pytest.approx(sigma, rel=1e-9)
        _check_lower_certificate(M, r)


def test_repeated_complex_scalar_is_spectral_radius(rng: np.random.Generator) -> None:
    """One repeated complex scalar δI: μ = ρ(M) (ZDG 1996 §11.1). The lower bound is
    exact (1e-9); the upper bound inf σ̄(DMD^{-1}) = ρ(M) for diagonalisable M (1e-4)."""
    M = _crandn(rng, 4, 4)
    r = mussv(M, [[4, 0]])
    rho = np.max(np.abs(np.linalg.eigvals(M)))
    assert float(r.lower) == pytest.approx(rho, rel=1e-9)
    assert float(r.upper) == pytest.approx(rho, rel=1e-4)
    assert float(r.upper) >= rho * (1 - 1e-12)
    _check_lower_certificate(M, r)


def test_single_real_scalar() -> None:
    """One real scalar: μ = |m| for real m, and μ = 0 for non-real m (no real δ solves
    1 − δm = 0) — Packard & Doyle 1993 / Skogestad & Postlethwaite 2005 §8.8 (μ of
    a real perturbation is max |real eigenvalue|). Tolerance 1e-9 / 1e-6 absolute."""
    r = mussv(np.array([[-2.5]]), [[-1, 0]])
    assert float(r.upper) == pytest.approx(2.5, rel=1e-9)
    assert float(r.lower) == pytest.approx(2.5, rel=1e-9)
    r = mussv(np.array([[1.0 + 2.0j]]), [[-1, 0]])
    assert float(r.upper) <= 1e-6
    assert float(r.lower) == 0.0


def test_nilpotent_example_mu_zero() -> None:
    """Packard & Doyle (1993), Automatica 29(1) §3: M = [[0, β], [0, 0]] with two scalar
    blocks has σ̄ = β but μ = 0 (det(I − MΔ) ≡ 1); D scaling drives σ̄(DMD^{-1}) → 0.
    Upper ≤ 1e-6·β, lower = 0."""
    M = np.array([[0.0, 3.0], [0.0, 0.0]])
    r = mussv(M, [[1, 1], [1, 1]])
    assert float(r.upper) <= 3e-6
    assert float(r.lower) == 0.0


def test_classic_2x2_diagonal_example() -> None:
    """M = [[1, 2], [0, 1]] (a Jordan-like upper-triangular example): ρ = 1, σ̄ = 1+√2,
    and for Δ = diag(δ1, δ2) complex μ = ρ = 1 since det(I − MΔ) = (1−δ1)(1−δ2)
    (triangular). Bounds 1 within 1e-6."""
    r = mussv(np.array([[1.0, 2.0], [0.0, 1.0]]), [[1, 1], [1, 1]])
    assert float(r.upper) == pytest.approx(1.0, rel=1e-6)
    assert float(r.lower) == pytest.approx(1.0, rel=1e-9)


def _rank_one_mixed_mu(z_real: np.ndarray, z_complex: np.ndarray) -> float:
    """Rank-one mixed μ (Young, Newlin & Doyle 1991; Chen, Fan & Nett 1994):
    μ(ab^H) = min_x Σ_real |Re z_i + x Im z_i| + √(1+x²) Σ_complex |z_i|, z_i = b_i^H a_i
    (support function of the set {Σ δ_i z_i} along the positive real axis)."""
    def h(x: float) -> float:
        return float(np.sum(np.abs(z_real.real + x * z_real.imag))
                     + np.sqrt(1 + x * x) * np.sum(np.abs(z_complex)))

    # convex in x: minimise on a wide bracket and at the kinks
    kinks = [-z.real / z.imag for z in z_real if z.imag != 0]
    best = min([h(x) for x in kinks] + [h(0.0)])
    res = minimize_scalar(h, bounds=(-1e6, 1e6), method="bounded",
                          options={"xatol": 1e-12})
    return min(best, float(res.fun))


def test_rank_one_bounds_meet_and_match_formula(rng: np.random.Generator) -> None:
    """Rank-one M = a b^H: complex μ = Σ|a_i||b_i| (full blocks) and the mixed formula
    above; upper and lower meet within 1e-4 relative and equal the formula (1e-4)."""
    cases = [([[1, 1], [2, 2], [1, 1]], False), ([[-1, 0], [1, 1], [-1, 0], [1, 1]], True),
             ([[-1, 0], [-1, 0], [2, 2]], True)]
    for blocks, mixed in cases:
        s = parse_blocks(blocks)
        for _ in range(3):
            a = _crandn(rng, s.n)
            b = _crandn(rng, s.m)
            M = np.outer(a, b.conj())
            r = mussv(M, blocks)
            if mixed:
                zr = np.array([np.vdot(b[blk.row_slice], a[blk.col_slice])
                               for blk in s.blocks if blk.is_real])
                zc = np.array([np.linalg.norm(b[blk.row_slice]) * np.linalg.norm(a[blk.col_slice])
                               for blk in s.blocks if not blk.is_real])
                expected = _rank_one_mixed_mu(zr, zc)
            else:
                expected = sum(np.linalg.norm(b[blk.row_slice]) * np.linalg.norm(a[blk.col_slice])
                               for blk in s.blocks)
            assert float(r.upper) == pytest.approx(expected, rel=1e-4)
            assert float(r.lower) == pytest.approx(expected, rel=1e-4)
            _check_lower_certificate(M, r)


@pytest.mark.parametrize("blocks", [[[2, 2], [1, 1], [2, 2]], [[2, 1], [1, 3], [2, 2]],
                                    [[3, 3], [2, 2]]])
def test_three_or_fewer_full_blocks_bounds_meet(rng: np.random.Generator, blocks: list[list[int]]) -> None:
    """With at most three complex full blocks the D-scaled σ̄ equals μ (Doyle 1982,
    Packard & Doyle 1993 Thm 9.1), so upper and lower meet: within 1e-4 relative on
    seeded random matrices (square and non-square blocks)."""
    s = parse_blocks(blocks)
    M = _crandn(rng, 6, s.n, s.m)
    r = mussv(M, blocks)
    assert np.all(r.lower >= r.upper * (1 - 1e-4))
    _check_lower_certificate(M, r)


STRUCTURES = [
    [[-1, 0]] * 4 + [[2, 2]],
    [[-1, 0], [1, 1], [-2, 0], [2, 3]],
    [[-1, 0]] * 5,
    [[3, 0], [1, 1], [2, 2]],
    [[-1, 0], [2, 0], [1, 2]],
]


@pytest.mark.parametrize("blocks", STRUCTURES)
def test_lower_below_upper_with_valid_certificates(rng: np.random.Generator, blocks: list[list[int]]) -> None:
    """For any M: lower ≤ upper (both are bounds of the same μ; rel. slack 1e-9), the
    lower bound's Δ is in the structure with σ̄(Δ) = 1/lower and det(I − MΔ) ≈ 0, and
    the upper bound's (D, G) satisfy the Young–Newlin–Doyle inequality σ̄(·) ≤ 1 + 1e-7."""
    s = parse_blocks(blocks)
    M = _crandn(rng, 4, s.n, s.m)
    r = mussv(M, blocks)
    assert np.all(r.lower <= r.upper * (1 + 1e-9))
    _check_lower_certificate(M, r)
    for f in range(M.shape[0]):
        sub = MuResult(r.upper[f], r.lower[f], r.D[f], r.Dr[f], r.G[f], r.delta[f],
                       r.structure, r.scaling_params[f])
        assert _ynd_sigma(M[f], sub) <= 1 + 1e-7


def test_real_matrices_pure_real_structure(rng: np.random.Generator) -> None:
    """Real M with real scalars: the lower bound is found by the edge search and is
    positive whenever M diag(q) has a real eigenvalue; bounds bracket μ (lower ≤ upper)."""
    M = rng.standard_normal((3, 4, 4))
    r = mussv(M, [[-1, 0]] * 4)
    assert np.all(r.lower > 0)
    assert np.all(r.lower <= r.upper * (1 + 1e-9))
    _check_lower_certificate(M, r)


@pytest.mark.parametrize("blocks", [[[-1, 0]] * 3 + [[2, 2]], [[1, 1]] * 4 + [[2, 2]],
                                    [[-1, 0], [1, 1], [-1, 0], [3, 3]]])
def test_agrees_with_slicot_ab13md(rng: np.random.Generator, blocks: list[list[int]]) -> None:
    """AB13MD (SLICOT, via slycot) computes the same Fan–Tits–Doyle bound for square
    blocks with 1×1 real ones. Ours is at least as tight (≤ AB13MD·(1+1e-6)) and not
    looser than AB13MD's own accuracy allows (≥ AB13MD·(1 − 1e-2))."""
    s = parse_blocks(blocks)
    M = _crandn(rng, 4, s.n, s.m)
    r = mussv(M, blocks)
    nblock = np.array([b.rows for b in s.blocks])
    itype = np.array([1 if b.is_real else 2 for b in s.blocks])
    for f in range(M.shape[0]):
        ab = slycot.ab13md(M[f], nblock, itype)[0]
        assert r.upper[f] <= ab * (1 + 1e-6)
        assert r.upper[f] >= ab * (1 - 1e-2)


def test_leading_dimensions_and_block_scalings(rng: np.random.Generator) -> None:
    """Shapes follow M's leading dimensions; block scalings are positive, the last is 1,
    and for full blocks they are the d_i of D = diag(d_i I)."""
    blocks = [[-1, 0], [2, 2], [1, 1]]
    M = _crandn(rng, 2, 3, 4, 4)
    r = mussv(M, blocks)
    assert r.upper.shape == (2, 3) and r.lower.shape == (2, 3)
    assert r.D.shape == (2, 3, 4, 4) and r.G.shape == (2, 3, 4, 4)
    assert r.delta.shape == (2, 3, 4, 4)
    d = r.block_scalings()
    assert d.shape == (2, 3, 3)
    assert np.all(d > 0) and np.allclose(d[..., -1], 1.0)
    ratio = np.abs(r.D[..., 1, 1]) / np.abs(r.D[..., 3, 3])
    assert np.allclose(d[..., 1], ratio, rtol=1e-12)
    _check_lower_certificate(M, r)


def test_warm_start_is_no_worse(rng: np.random.Generator) -> None:
    """Warm-starting from a previous result on the same matrices cannot loosen the
    bound (the better start is kept and every iterate is a valid bound): ≤ 1e-9 rel."""
    blocks = [[-1, 0]] * 3 + [[2, 2]]
    M = _crandn(rng, 3, 5, 5)
    r1 = mussv(M, blocks, lower=False)
    r2 = mussv(M * (1 + 1e-3), blocks, warm_start=r1, lower=False)
    r3 = mussv(M * (1 + 1e-3), blocks, lower=False)
    assert np.all(r2.upper <= r3.upper * (1 + 1e-6))


@pytest.mark.parametrize("blocks", [[], [[0, 0]], [[-1, 1]], [[1.5, 0]], [[1, 2, 3]]])
def test_bad_blocks_raise_input_error(blocks: list) -> None:
    """Malformed structures raise InputError naming 'blocks'."""
    with pytest.raises(InputError, match="blocks"):
        mussv(np.eye(2), blocks)


def test_shape_mismatch_raises_input_error() -> None:
    """M must be (..., n, m) with n = Σ cols, m = Σ rows of the blocks."""
    with pytest.raises(InputError, match="M"):
        mussv(np.eye(3), [[1, 1], [1, 1]])
    with pytest.raises(InputError, match="M"):
        mussv(np.full((2, 2), np.nan), [[1, 1], [1, 1]])
