"""Tests of the H∞ K-step (ridecontrol.robust.hinf) and the closed loop it forms (robust.interconnect)."""

from __future__ import annotations

import control
import numpy as np
import pytest

from helpers.random_systems import stable_system
from ridecontrol.errors import InputError, UnstableSystemError
from ridecontrol.robust.freqresp import freqresp
from ridecontrol.robust.hinf import balance_states, closed_loop_spectral_abscissa, hinf_synthesis, norm_below
from ridecontrol.robust.interconnect import closed_loop


def control_sensitivity_plant(a: float, b: float) -> control.StateSpace:
    """z = u, y = w + G u with G = b/(s − a): the closed loop (u = K y) is K S."""
    return control.StateSpace([[a]], [[0.0, b]], [[0.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])


@pytest.mark.parametrize("a,b", [(1.0, 1.0), (2.0, 0.5), (0.3, 3.0)])
def test_optimal_gamma_matches_hankel_formula(a: float, b: float) -> None:
    """min over stabilising K of ‖K S‖∞ for G = b/(s − a), a > 0, is 2a/b.

    It is the inverse of the Hankel singular value b/(2a) of the mirror image
    b/(s + a) (Glover 1986, robust stabilisation against additive uncertainty).
    The bisection tolerance is 1e-3 relative, so γ must lie in [2a/b, 2a/b·(1 + 2e-3)].
    """
    res = hinf_synthesis(control_sensitivity_plant(a, b), nmeas=1, ncon=1, gamma_tol=1e-3)
    expected = 2.0 * a / b
    assert expected * (1 - 1e-6) <= res.gamma <= expected * (1 + 2e-3)
    assert res.gamma_lower <= expected * (1 + 1e-6)


@pytest.mark.parametrize("extra", [1, 2])
def test_zero_performance_outputs_leave_the_optimum_unchanged(extra: int) -> None:
    """Appending zero performance outputs (z = [u; 0…]) changes no closed-loop norm, so the
    optimum stays 2a/b (the Hankel formula above, 1e-3 bisection tolerance). The plant then has
    more performance outputs than exogenous inputs, so hinf_synthesis pads it with zero exogenous
    columns: the padding must not move the optimum, and the returned closed loop keeps one input."""
    a, b = 1.0, 1.0
    P = control_sensitivity_plant(a, b)
    rows = np.zeros((extra, 1))
    C = np.vstack([P.C[:1], rows, P.C[1:]])
    D = np.vstack([P.D[:1], np.zeros((extra, 2)), P.D[1:]])
    res = hinf_synthesis(control.StateSpace(P.A, P.B, C, D), nmeas=1, ncon=1, gamma_tol=1e-3)
    assert 2 * a / b * (1 - 1e-6) <= res.gamma <= 2 * a / b * (1 + 2e-3)
    assert res.closed_loop.ninputs == 1 and res.closed_loop.noutputs == 1 + extra


def test_closed_loop_is_stable_and_within_gamma() -> None:
    """The returned K stabilises P and ‖F_l(P, K)‖∞ ≤ γ.

    The norm is checked independently with python-control's ``linfnorm`` (SLICOT AB13DD)
    and with a frequency sweep, both to 1e-6 relative.
    """
    P = control_sensitivity_plant(1.0, 1.0)
    res = hinf_synthesis(P, 1, 1)
    cl = closed_loop(P, res.K, 1, 1)
    assert closed_loop_spectral_abscissa(cl) < 0
    assert control.linfnorm(cl)[0] <= res.gamma * (1 + 1e-6)
    sweep = np.linalg.svd(freqresp(cl, np.logspace(-3, 3, 2000)), compute_uv=False).max()
    assert sweep <= res.gamma * (1 + 1e-6)


def test_closed_loop_is_the_lower_lft_with_positive_feedback(rng) -> None:
    """F_l(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21 (u = K y) at every test frequency, from the
    responses of P and K alone (relative 1e-9), with a feed-through in both P22 and K."""
    P = stable_system(rng, 4, 3, 3, feedthrough=0.3)
    K = stable_system(rng, 2, 1, 1, feedthrough=0.2)
    w = np.logspace(-2, 2, 15)
    p, k = freqresp(P, w), freqresp(K, w)
    p11, p12, p21, p22 = p[:, :2, :2], p[:, :2, 2:], p[:, 2:, :2], p[:, 2:, 2:]
    expected = p11 + p12 @ k @ np.linalg.solve(np.eye(1)[None] - p22 @ k, p21)
    np.testing.assert_allclose(freqresp(closed_loop(P, K, 1, 1), w), expected, rtol=1e-9, atol=1e-12)


def test_closed_loop_refuses_an_ill_posed_loop() -> None:
    """With D22 Dk = 1 the algebraic loop y = D22 u, u = Dk y has no unique solution."""
    P = control.StateSpace([[-1.0]], [[1.0, 1.0]], [[1.0], [1.0]], [[0.0, 0.0], [0.0, 2.0]])
    K = control.StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[0.5]])
    with pytest.raises(UnstableSystemError, match="ill-posed"):
        closed_loop(P, K, 1, 1)


def test_norm_below_brackets_the_hinf_norm(rng) -> None:
    """Hamiltonian test: ‖G‖∞ < γ is True at 1.001·‖G‖∞ and False at 0.999·‖G‖∞, with
    ‖G‖∞ from python-control (AB13DD), for random stable systems (seeded)."""
    for _ in range(5):
        n = int(rng.integers(2, 6))
        G = stable_system(rng, n, 2, 2, feedthrough=0.1)
        norm = control.norm(G, p="inf")
        assert norm_below(G, 1.001 * norm)
        assert not norm_below(G, 0.999 * norm)


def test_balancing_keeps_the_transfer_function(rng) -> None:
    """TB01ID balancing is a state similarity: the frequency response is unchanged (1e-9)."""
    G = stable_system(rng, 6, 2, 3)
    A = np.asarray(G.A) @ np.diag(10.0 ** rng.uniform(-3, 3, 6))
    G = control.StateSpace(A - 10 * np.abs(A).max() * np.eye(6), G.B, G.C, G.D)
    w = np.logspace(-2, 3, 20)
    np.testing.assert_allclose(freqresp(balance_states(G), w), freqresp(G, w), rtol=1e-9, atol=1e-12)


def test_bad_inputs_raise_input_error() -> None:
    """Out-of-range dimensions and a rank-deficient D12 are rejected with the field named."""
    P = control_sensitivity_plant(1.0, 1.0)
    with pytest.raises(InputError, match="ncon"):
        hinf_synthesis(P, 1, 2)
    with pytest.raises(InputError, match="nmeas"):
        hinf_synthesis(P, 0, 1)
    singular = control.StateSpace(P.A, P.B, P.C, [[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(InputError, match="D12"):
        hinf_synthesis(singular, 1, 1)


def test_imaginary_axis_zero_is_reported_as_input_error() -> None:
    """P12 = s/(s + 1) has a zero at s = 0, violating SB10AD's assumption (A3): no γ can
    help, so the plant is rejected with InputError naming P, not bisected to the limit."""
    # x' = -x + u; z = -x + u (= s/(s+1) u); y = x + w
    P = control.StateSpace([[-1.0]], [[0.0, 1.0]], [[-1.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])
    with pytest.raises(InputError, match="P"):
        hinf_synthesis(P, 1, 1)
