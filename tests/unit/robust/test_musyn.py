"""Tests of D–K μ-synthesis (ridecontrol.robust.musyn).

The test problem is Skogestad & Postlethwaite's distillation column with input
uncertainty and a performance weight (Multivariable Feedback Control, 2nd ed., §8.12;
the same plant as benchmarks/musyn.py, rebuilt in tests/helpers/distillation.py so the tests stand alone), on a
coarse grid with few iterations to stay fast.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest
import slycot

from helpers.distillation import GRID, distillation_plant
from helpers.random_systems import stable_system
from ridecontrol.errors import InputError
from ridecontrol.robust.freqresp import freqresp
from ridecontrol.robust.hinf import closed_loop_spectral_abscissa
from ridecontrol.robust.interconnect import closed_loop
from ridecontrol.robust.mu import mussv, parse_blocks
from ridecontrol.robust.musyn import musyn

BLOCKS = [[1, 1], [1, 1], [2, 2]]


@pytest.fixture(scope="module")
def result():
    return musyn(distillation_plant(), 2, 2, BLOCKS, GRID, max_iter=4, patience=4)


def test_first_iterate_is_plain_hinf(result) -> None:
    """Iteration 1 uses D = I, so its γ is the H∞-optimal ‖F_l(P, K)‖∞; S&P report
    γ = 1.1823 for it (§8.12.4, their grid/tolerances) — we require 1.18 ± 0.01 — and
    μ ≤ γ (μ is bounded by σ̄ for any structure), to 1e-6."""
    first = result.history[0]
    assert first.gamma == pytest.approx(1.18, abs=0.01)
    assert first.mu_upper <= first.gamma * (1 + 1e-6)


def test_best_iterate_is_stable_and_no_worse_than_any(result) -> None:
    """The returned loop is internally stable; its μ is ≤ the first iterate's and equal
    to the minimum over the stable iterates of the history (best-iterate rule, exact)."""
    assert closed_loop_spectral_abscissa(result.closed_loop) < 0
    stable = [h.mu_upper for h in result.history if h.stable]
    assert result.mu == min(stable)
    assert result.mu <= result.history[0].mu_upper
    assert result.history[result.best_iteration - 1].mu_upper == result.mu


def test_returned_controller_is_the_best_one(result) -> None:
    """Recomputing μ of F_l(P, K) for the returned K with mussv reproduces the best
    iterate's peak (1e-6 relative), and the history's lower bounds never exceed the
    upper bounds (μ bounds, 1e-9)."""
    N = closed_loop(distillation_plant(), result.K, 2, 2)
    again = mussv(freqresp(N, GRID), BLOCKS, lower=False)
    assert float(np.max(again.upper)) == pytest.approx(result.mu, rel=1e-6)
    for h in result.history:
        assert h.mu_lower <= h.mu_upper * (1 + 1e-9)


def test_dk_improves_on_hinf(result) -> None:
    """D-scaling must help on this problem: after 4 iterations μ < 1.05 (S&P's second
    iterate already reaches 1.024) against 1.18 for plain H∞."""
    assert result.mu < 1.05


def test_mu_agrees_with_slicot_ab13md(result) -> None:
    """For this all-complex square structure SLICOT AB13MD computes the same D-scaled
    upper bound: the best closed loop's peak agrees to 1e-4 relative."""
    N_omega = freqresp(result.closed_loop, GRID)
    peak = max(slycot.ab13md(M, np.array([1, 1, 2]), np.array([2, 2, 2]))[0] for M in N_omega)
    assert peak == pytest.approx(result.mu, rel=1e-4)


def test_history_table_columns(result) -> None:
    """The history table has one row per iteration and the documented columns."""
    table = result.history_table()
    assert set(table) >= {"iteration", "gamma", "mu_upper", "mu_lower", "controller_order", "wall_time"}
    assert list(table["iteration"]) == list(range(1, len(result.history) + 1))


def test_mixed_evaluation_never_exceeds_complex_cover(caplog) -> None:
    """Real perturbations are a subset of complex ones, so each iterate's mixed μ upper
    bound is ≤ its complex-cover bound (1e-3 relative slack for the optimiser). The progress
    records count both phases against one total, max_iter + g_iter, never past it."""
    with caplog.at_level(logging.DEBUG, logger="ridecontrol.robust.musyn"):
        res = musyn(distillation_plant(), 2, 2, [[-1, 0], [-1, 0], [2, 2]], GRID, max_iter=2, real="mixed")
    for h in res.history:
        assert h.mu_upper <= h.mu_upper_complex * (1 + 1e-3)
    progress = [r.progress for r in caplog.records if hasattr(r, "progress")]
    assert progress and {p.total for p in progress} == {2 + 2}
    assert [p.done for p in progress] == [h.iteration for h in res.history]


@pytest.mark.parametrize("blocks,field", [
    ([[1, 1], [1, 1], [2, 3]], "blocks"),
    ([[1, 1], [0, 1], [2, 2]], "blocks[1]"),
    ([[-1, 1], [1, 1], [2, 2]], "blocks[0]"),
])
def test_bad_blocks_raise_input_error(blocks, field) -> None:
    """Block structures that do not match P's w/z sizes or the MATLAB convention are rejected."""
    with pytest.raises(InputError, match=field.replace("[", r"\[").replace("]", r"\]")):
        musyn(distillation_plant(), 2, 2, blocks, GRID, max_iter=1)


def test_bad_real_mode_raises_input_error() -> None:
    """Only the documented real-block modes are accepted."""
    with pytest.raises(InputError, match="real"):
        musyn(distillation_plant(), 2, 2, BLOCKS, GRID, real="ignore")


def test_block_structure_round_trips_matlab_pairs() -> None:
    """[-k, 0], [k, 0] and [r, c] come back unchanged as integers from the one parser."""
    np.testing.assert_array_equal(parse_blocks([[-3, 0], [2, 0], [1, 2]]).pairs(), [[-3, 0], [2, 0], [1, 2]])


@pytest.mark.parametrize("blocks", [[[1, 1], [0, 1], [2, 2]], [[1.5, 0], [1, 1], [2, 2]], [[1, 1], [1], [2, 2]]])
def test_musyn_reports_the_block_parsers_message(blocks) -> None:
    """musyn validates the structure with blocks.parse_blocks: the same field and message."""
    with pytest.raises(InputError) as ours:
        musyn(distillation_plant(), 2, 2, blocks, GRID, max_iter=1)
    with pytest.raises(InputError) as parser:
        parse_blocks(blocks)
    assert (ours.value.field, ours.value.message) == (parser.value.field, parser.value.message)


def test_best_iterate_rule_with_overshooting_iterates() -> None:
    """With a strong over-relaxation (β = 2, no backtracking) later iterates overshoot; the result must
    still be the lowest-μ iterate, not the last one, and recomputing μ for the returned
    K reproduces it (1e-6 relative). The test first checks that an overshoot happened."""
    res = musyn(distillation_plant(), 2, 2, BLOCKS, GRID, max_iter=4, patience=4, relaxation=2.0,
                relaxation_slack=1e9)
    mus = [h.mu_upper for h in res.history]
    assert res.best_iteration < len(mus) and mus[-1] > min(mus)  # precondition: the last is not best
    assert res.mu == min(mus)
    N = closed_loop(distillation_plant(), res.K, 2, 2)
    assert float(np.max(mussv(freqresp(N, GRID), BLOCKS, lower=False).upper)) == pytest.approx(res.mu, rel=1e-6)


def test_default_grid_spans_the_plant_dynamics() -> None:
    """The distillation plant's poles are 1e-6 (the moved integrator, ignored: slower than
    1e-5 × the fastest), 1/75 and 2 rad/s, so the default grid runs from 10^floor(log10(0.1/75))
    = 1e-3 to 10^ceil(log10(20)) = 1e2 rad/s at 20 points per decade."""
    from ridecontrol.robust.musyn import default_frequency_grid

    grid = default_frequency_grid(distillation_plant())
    assert grid[0] == pytest.approx(1e-3) and grid[-1] == pytest.approx(1e2)
    assert grid.size == 101


def test_state_space_scaling_matches_frequency_domain_scaling(rng) -> None:
    """Plumbing identity for non-square full blocks: with blocks [[1, 2], [2, 1]] (Δ₁ is
    1×2, Δ₂ is 2×1), the w→z part of scale_plant(P, D_L, D_R⁻¹) equals
    D_L(jω) P₁₁(jω) D_R(jω)⁻¹ with D_L = diag(d₁, d₁, d₂) (block outputs) and
    D_R = diag(d₁, d₂, d₂) (block inputs), to 1e-10 relative."""
    from ridecontrol.robust.dfit import DScaleFit
    from ridecontrol.robust.interconnect import scale_plant
    from ridecontrol.robust.musyn import _block_dims, _scalings

    P = stable_system(rng, 4, 4, 4, feedthrough=1.0)
    d1 = DScaleFit(order=1, error=0.0, gain=2.0, zeros=np.array([-3.0 + 0j]), poles=np.array([-0.5 + 0j]))
    d2 = DScaleFit(order=0, error=0.0, gain=1.0, zeros=np.zeros(0, complex), poles=np.zeros(0, complex))
    rows, cols = _block_dims(parse_blocks([[1, 2], [2, 1]]).pairs())
    left, right_inv = _scalings([d1, d2], rows, cols)
    scaled = scale_plant(P, left, right_inv, nmeas=1, ncon=1)
    w = np.logspace(-2, 2, 9)
    got = freqresp(scaled, w)[:, :3, :3]
    r1 = freqresp(d1.system, w)[:, 0, 0]
    one = np.ones_like(r1)
    DL = np.stack([np.diag([a, a, b]) for a, b in zip(r1, one)])
    DR_inv = np.stack([np.diag([1 / a, 1 / b, 1 / b]) for a, b in zip(r1, one)])
    expected = DL @ freqresp(P, w)[:, :3, :3] @ DR_inv
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-12)


@pytest.mark.slow
def test_distillation_robust_performance_below_one() -> None:
    """Issue 4 target on S&P §8.12 (design grid logspace(−3, 3, 61), default settings):
    peak μ ≤ 1.00 with an internally stable loop; the book's μ-optimal value is near
    0.97–0.98, so μ must also stay ≥ 0.95 (a lower value would mean a broken bound),
    and the achieved lower bound must be within 1e-3 of the upper bound."""
    res = musyn(distillation_plant(), 2, 2, BLOCKS, np.logspace(-3, 3, 61))
    assert res.mu <= 1.0
    assert res.mu >= 0.95
    assert res.mu_lower >= res.mu * (1 - 1e-3)
    assert closed_loop_spectral_abscissa(res.closed_loop) < 0
