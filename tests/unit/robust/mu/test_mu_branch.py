"""Branch and bound on the real parameters of mixed μ (ridecontrol.robust.mu._branch).

The maths checked:

* the bounds bracket μ and the branch-and-bound upper bound never exceeds mussv's D–G
  bound (it is the smallest level at which a cover of boxes was cleared, and the D–G
  bound is kept when none was);
* without real blocks there is nothing to branch on: the result is mussv's;
* a known μ: for a *real* M whose blocks are 1×1 scalars, real or complex, μ is the
  largest real eigenvalue modulus of ``M·diag(v)`` over the vertices v ∈ {±1}^n
  (proof in :func:`vertex_mu`), and on such a problem where the D–G bound is 6 % high
  the branch and bound converges to within its tolerance of it;
* that the real directions of the box centres alone find a decoupled real parameter;
* the recentring identity ``det(I − MΔ) = det(I − MC)·det(I − NΔ_N)`` for
  ``Δ = C + WΔ_N``, and that a box whose centre makes ``I − MC`` singular is flagged.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ridecontrol.errors import InputError
from ridecontrol.robust.mu import mu_branch_and_bound, mussv, parse_blocks
from ridecontrol.robust.mu._branch import box_matrices, box_perturbation, centre_lower

MIXED = [[-1, 0]] * 3 + [[2, 2]]


def vertex_mu(M: np.ndarray) -> float:
    """μ of a real n×n M with n 1×1 scalar blocks (real or complex): max over vertices of ρ_R(M·diag(v)).

    With complex scalars c among them: det(I − MΔ) is affine in each c with real
    coefficients (M and the real δ real), so a singular Δ has c real, or any c, c = 0
    included: the smallest singular Δ can be taken real. With all δ real,
    f(δ) = det(I − M diag(δ)) is multi-affine and real, so over the box [−k, k]^n it
    takes its extreme values at vertices, and (the box being connected, f(0) = 1) it
    vanishes in the box iff f(kv) ≤ 0 at some vertex v. Along a ray, f(kv) first
    vanishes at k = 1/λ for the largest positive real eigenvalue λ of M·diag(v); as −v
    is also a vertex, μ = 1/k_min = max_v max{|λ| : λ a real eigenvalue of M·diag(v)}.
    """
    best = 0.0
    for v in itertools.product([-1.0, 1.0], repeat=M.shape[0]):
        ev = np.linalg.eigvals(M * np.array(v)[None, :])
        real = ev[np.abs(ev.imag) <= 1e-9 * (1.0 + np.abs(ev))].real
        if real.size:
            best = max(best, float(np.abs(real).max()))
    return best


def test_bounds_bracket_mu_and_never_exceed_the_plain_upper_bound(rng: np.random.Generator) -> None:
    M = rng.standard_normal((3, 5, 5)) + 1j * rng.standard_normal((3, 5, 5))
    r = mu_branch_and_bound(M, MIXED, rel_tol=0.01)
    structure = parse_blocks(MIXED)
    assert np.all(r.lower <= r.upper * (1 + 1e-12))
    assert np.all(r.upper <= r.plain_upper + 1e-9)
    np.testing.assert_array_equal(r.converged, r.upper <= 1.01 * r.lower * (1 + 1e-12))
    # each lower bound is achieved: Δ in the structure, ‖Δ‖ = 1/lower, I − MΔ singular
    assert np.all(r.lower > 0)
    np.testing.assert_allclose(structure.structured_norm(r.delta) * r.lower, 1.0, rtol=1e-9)
    assert np.all(structure.off_structure_norm(r.delta) <= 1e-12)
    smin = np.linalg.svd(np.eye(5) - M @ r.delta, compute_uv=False)[:, -1]
    assert np.all(smin <= 1e-7 * (1 + np.linalg.norm(M, 2, axis=(1, 2)) / r.lower))


def test_all_complex_structure_is_mussv_unchanged(rng: np.random.Generator) -> None:
    M = rng.standard_normal((4, 4)) + 1j * rng.standard_normal((4, 4))
    blocks = [[1, 1], [1, 1], [2, 2]]
    ref = mussv(M, blocks)
    r = mu_branch_and_bound(M, blocks)
    assert float(r.upper) == float(ref.upper) == float(r.plain_upper)
    assert float(r.lower) == float(ref.lower)
    assert int(r.boxes) == 0


def test_converges_to_the_vertex_mu_of_a_real_matrix() -> None:
    # three real scalars and one complex scalar around a real M: μ is the vertex formula
    M = np.array([[-0.80, -1.32, -0.25, 0.42],
                  [1.14, 0.11, -0.55, -0.78],
                  [0.75, 1.63, 0.27, -1.23],
                  [-0.96, 1.60, 0.20, -1.73]])
    blocks = [[-1, 0]] * 3 + [[1, 1]]
    mu = vertex_mu(M)
    r = mu_branch_and_bound(M, blocks, rel_tol=1e-3)
    assert float(r.plain_upper) > 1.05 * mu          # the D–G bound alone is 6 % high here
    assert bool(r.converged) and int(r.boxes) > 0
    assert float(r.lower) <= mu * (1 + 1e-9) and float(r.upper) >= mu * (1 - 1e-9)
    assert float(r.upper) <= mu * (1 + 1e-3) * (1 + 1e-12)


def test_triangular_scalar_and_zero_matrices() -> None:
    # triangular M, real scalars: det(I − MΔ) = Π(1 − m_ii δ_i) vanishes only at δ_i = 1/m_ii with
    # m_ii real, so μ = max |m_ii| over the real diagonal entries (here 2; 0.5j counts 0)
    r = mu_branch_and_bound(np.array([[2.0, 1.0], [0.0, 0.5j]]), [[-1, 0], [-1, 0]])
    assert float(r.upper) == pytest.approx(2.0, rel=1e-9) and float(r.lower) == pytest.approx(2.0, rel=1e-9)
    # one real scalar around an imaginary m: never singular, μ = 0
    r = mu_branch_and_bound(np.array([[2.0j]]), [[-1, 0]])
    assert float(r.upper) == pytest.approx(0.0, abs=1e-9) and bool(r.converged)
    r = mu_branch_and_bound(np.zeros((2, 3, 3)), [[-1, 0], [2, 2]])
    assert r.upper.shape == (2,) and np.all(r.upper == 0) and np.all(r.converged)


def test_recentring_identity_and_singular_centre(rng: np.random.Generator) -> None:
    blocks = [[-1, 0], [-2, 0], [2, 1]]                # a repeated real scalar and a non-square block
    structure = parse_blocks(blocks)
    M = rng.standard_normal((structure.n, structure.m)) + 1j * rng.standard_normal((structure.n, structure.m))
    beta, centres, widths = 1.7, np.array([[0.5, -0.25]]), np.array([[0.5, 0.25]])
    N, ok = box_matrices(M, structure, beta, centres, widths)
    assert ok.all()
    # Δ_N in the structure: the real δ of box j is (c_j + w_j s_j)/β, the complex block Δ_c/β
    dn = structure.assemble([np.array(0.3), np.array(-0.9), rng.standard_normal((2, 1)) * 0.4])
    delta = box_perturbation(structure, beta, centres, widths, dn[None])[0]
    np.testing.assert_allclose(delta[0, 0], (0.5 + 0.5 * 0.3) / beta)
    np.testing.assert_allclose(np.diag(delta[1:3, 1:3]), (-0.25 + 0.25 * -0.9) / beta)
    C = box_perturbation(structure, beta, centres, widths, np.zeros_like(dn)[None])[0]
    lhs = np.linalg.det(np.eye(structure.n) - M @ delta)
    rhs = np.linalg.det(np.eye(structure.n) - M @ C) * np.linalg.det(np.eye(structure.n) - N[0] @ dn)
    np.testing.assert_allclose(lhs, rhs, rtol=1e-10)
    # a centre with det(I − MC) = 0 is itself destabilising: flagged, not analysed
    M1 = np.diag([2.0, 1.0])
    N1, ok1 = box_matrices(M1, parse_blocks([[-1, 0], [-1, 0]]), 1.0, np.array([[0.5, 0.0], [0.0, 0.0]]),
                           np.full((2, 2), 0.5))
    assert not ok1[0] and ok1[1] and np.all(N1[0] == 0)


def test_centre_directions_find_a_decoupled_real_parameter() -> None:
    # M = diag(2, 0.5), a real δ and a complex c: det(I − MΔ) = (1 − 2δ)(1 − 0.5c), μ = max(2, 0.5) = 2,
    # reached by δ = 1/2 alone: a real eigenvalue 2·c_1 of M·diag(c_1, 0) at any centre with c_1 ≠ 0
    structure = parse_blocks([[-1, 0], [1, 1]])
    value, delta = centre_lower(np.diag([2.0, 0.5]), structure, np.array([[0.0], [-0.5], [0.25]]))
    assert value == pytest.approx(2.0, rel=1e-12)
    np.testing.assert_allclose(delta, np.diag([0.5, 0.0]), atol=1e-15)
    assert centre_lower(np.diag([2.0, 0.5]), structure, np.zeros((1, 1))) == (0.0, None)


def test_rejects_bad_options() -> None:
    with pytest.raises(InputError, match="rel_tol"):
        mu_branch_and_bound(np.eye(2), [[-1, 0], [1, 1]], rel_tol=0.0)
    with pytest.raises(InputError, match="max_boxes"):
        mu_branch_and_bound(np.eye(2), [[-1, 0], [1, 1]], max_boxes=0)
