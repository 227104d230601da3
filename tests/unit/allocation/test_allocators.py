"""Tests of the allocators (exact, GA + pattern search, pseudo-inverse) against the problem's definition."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from ridecontrol.actuators import ActuatorSet
from ridecontrol.allocation import (AllocationResult, Allocator, ExactAllocator, GeneticPatternAllocator,
                                    GeneticPatternParameters, PseudoInverseAllocator)
from ridecontrol.allocation.genetic import adaptive_rate
from ridecontrol.allocation.reference import dense_search_allocate, dense_search_residual
from ridecontrol.constants import knots_to_ms
from ridecontrol.errors import InputError

DEG = math.pi / 180
ACT = ActuatorSet.default()
EXACT = ExactAllocator(ACT)
GA = GeneticPatternAllocator(ACT, seed=1)
PINV = PseudoInverseAllocator(ACT)
LIMIT_SLACK = 1e-12  # rad: round-off allowed on limits

unit = st.floats(0.0, 1.0)
dts = st.floats(0.02, 0.1)


def previous_from(u: tuple[float, float, float]) -> tuple[float, float, float]:
    """Map unit numbers to previous angles inside the limits."""
    lo, hi = ACT.limits.lower, ACT.limits.upper
    return tuple(lo[i] + u[i] * (hi[i] - lo[i]) for i in range(3))


def reachable_demand(prev, dt, u) -> tuple[float, float]:
    """Force/moment of angles drawn inside this step's feasible box: reachable by construction."""
    box = ACT.feasible_intervals(prev, dt)
    angles = tuple(lo + ui * (hi - lo) for (lo, hi), ui in zip(box, u))
    return ACT.force_moment(angles)


def assert_within_limits(result: AllocationResult, prev, dt) -> None:
    """Angles inside the angle limits and |Δα| ≤ rate·Δt, to round-off."""
    assert ACT.limits.violation(prev, result.angles, dt) <= LIMIT_SLACK


# ---------------------------------------------------------------- exact vs brute force
@settings(max_examples=15, deadline=None)
@given(p=st.tuples(unit, unit, unit), u=st.tuples(unit, unit, unit), dt=dts)
def test_exact_matches_brute_force_on_reachable_demands(p, u, dt):
    """Exact energy ≤ dense-search energy·(1 + 1e-6) and meets the demand (1e-9 of the scales).

    Relative to max(|E_bf|, 1e-5·energy_scale ≈ 1.2 J).

    The dense search (reference.py) scans fin × flap grids with bisection onto the
    equality manifold and zooms; its optimum can only be ≥ the true one, so the
    exact allocator must never be worse, and it is within 1e-4 of it (grid accuracy).
    """
    prev = previous_from(p)
    demand = reachable_demand(prev, dt, u)
    res = EXACT.allocate(demand, prev, dt)
    assert res.reachable
    assert abs(res.residual[0]) <= 1e-9 * ACT.force_scale
    assert abs(res.residual[1]) <= 1e-9 * ACT.moment_scale
    ref = dense_search_allocate(ACT, demand, prev, dt, n_fin=201, n_flap=201, n_tab=1001, zooms=3)
    assert ref is not None
    floor = 1e-5 * ACT.energy_scale  # ≈ 1.2 J: "relative" is undefined where the optimum is ~0 J
    gap = (res.energy - ref[1]) / max(abs(ref[1]), floor)
    assert gap <= 1e-6
    assert gap >= -1e-4


@settings(max_examples=10, deadline=None)
@given(p=st.tuples(unit, unit, unit), dt=dts, f=st.floats(-3, 3), m=st.floats(-3, 3))
def test_exact_unreachable_is_closest_achievable(p, dt, f, m):
    """For any demand the exact weighted residual ≤ the least residual on a dense 41³ grid of the box.

    Demands up to 3× the force/moment scales, so most are unreachable.
    """
    prev = previous_from(p)
    demand = (f * ACT.force_scale, m * ACT.moment_scale)
    res = EXACT.allocate(demand, prev, dt)
    r_exact = ACT.weighted_residual(demand, res.achieved)
    r_grid = dense_search_residual(ACT, demand, prev, dt, n=41)
    assert r_exact <= r_grid + 1e-12
    assert_within_limits(res, prev, dt)


def test_exact_uses_post_stall_branch_when_cheaper():
    """Near the negative stall, C_L = target has two effective angles; the exact allocator
    examines both (iterations = 2) and its energy is ≤ the dense search's (1e-6)."""
    prev = (-15 * DEG, -12 * DEG, 5 * DEG)  # α_e ≈ −22.3°, just past the negative stall at −22.05°
    dt = 0.1
    demand = ACT.force_moment((-14.6 * DEG, -12.5 * DEG, 5 * DEG))
    res = EXACT.allocate(demand, prev, dt)
    assert res.iterations == 2
    ref = dense_search_allocate(ACT, demand, prev, dt)
    assert res.energy <= ref[1] + 1e-6 * max(abs(ref[1]), 1e-5 * ACT.energy_scale)


# ---------------------------------------------------------------- limits, every allocator
@settings(max_examples=12, deadline=None)
@given(p=st.tuples(unit, unit, unit), dt=dts, f=st.floats(-1.5, 1.5), m=st.floats(-1.5, 1.5))
def test_no_allocator_violates_angle_or_rate_limits(p, dt, f, m):
    """Exact, GA + pattern search and pseudo-inverse stay within angle and rate limits for any demand."""
    prev = previous_from(p)
    demand = (f * ACT.force_scale, m * ACT.moment_scale)
    for allocator in (EXACT, GA, PINV):
        res = allocator.allocate(demand, prev, dt)
        assert_within_limits(res, prev, dt)
        # the reported numbers are the model's for those angles (independent check)
        fm = ACT.force_moment(res.angles)
        assert res.achieved == pytest.approx(fm, rel=1e-12, abs=1e-6)
        assert res.energy == pytest.approx(ACT.driving_energy(prev, res.angles, dt), rel=1e-12, abs=1e-9)


# ---------------------------------------------------------------- GA
@pytest.mark.parametrize("case", range(6))
def test_genetic_pattern_energy_within_one_percent(case):
    """On reachable demands the GA + Hooke–Jeeves energy is within 1 % of the exact optimum
    and the demand is met to 1e-6 of the force scale (issue 3 acceptance)."""
    rng = np.random.default_rng(100 + case)
    prev = previous_from(tuple(rng.random(3)))
    dt = float(rng.uniform(0.03, 0.1))
    demand = reachable_demand(prev, dt, tuple(rng.random(3)))
    opt = EXACT.allocate(demand, prev, dt)
    res = GA.allocate(demand, prev, dt)
    assert abs(res.energy - opt.energy) <= 0.01 * max(abs(opt.energy), 1e-5 * ACT.energy_scale)
    assert abs(res.residual[0]) <= 1e-6 * ACT.force_scale


def test_genetic_is_reproducible_with_a_seed():
    """Same seed, same sequence of calls → identical angles (determinism)."""
    prev, dt = (0.02, -0.01, 0.05), 0.05
    demand = reachable_demand(prev, dt, (0.3, 0.7, 0.4))
    a = GeneticPatternAllocator(ACT, seed=7).allocate(demand, prev, dt)
    b = GeneticPatternAllocator(ACT, seed=7).allocate(demand, prev, dt)
    assert a.angles == b.angles


def test_adaptive_rate_eq24_end_points():
    """Eq. 24: rate = P1 at and above the mean fitness, P2 at the best, cosine in between (exact)."""
    fit = np.array([0.0, 0.5, 1.0, 2.0])  # f_min = 0, f_avg = 1
    rates = adaptive_rate(fit, 0.0, 1.0, 0.8, 0.4)
    assert rates[0] == pytest.approx(0.4)
    assert rates[1] == pytest.approx(0.5 * 0.4 * math.cos(math.pi * 0.5) + 0.6)
    assert rates[2] == pytest.approx(0.8)
    assert rates[3] == pytest.approx(0.8)


def test_genetic_parameters_defaults_are_the_papers():
    """Population 100, initial rates 0.3/0.2, T_start/T_end 0.4/0.8, ratio 0.25, tol 0.01 over 5 generations."""
    p = GeneticPatternParameters()
    assert (p.population, p.initial_crossover, p.initial_mutation) == (100, 0.3, 0.2)
    assert (p.crossover_low, p.crossover_high, p.ratio) == (0.4, 0.8, 0.25)
    assert (p.tolerance, p.stall_generations) == (0.01, 5)
    assert p.mutation_low == pytest.approx(0.05)
    with pytest.raises(InputError, match="population"):
        GeneticPatternParameters(population=7)


# ---------------------------------------------------------------- pseudo-inverse
def test_pinv_is_minimum_norm_for_the_linearised_model():
    """Unclipped, the baseline's angles solve the linearised 2×3 system B·u = d − d0 (1e-9 relative)."""
    prev, dt = (0.0, 0.0, 5 * DEG), 1.0  # 13.5° of travel: no rate clipping
    demand = (ACT.force_moment((0, 0, 0))[0] + 5e5, ACT.force_moment((0, 0, 0))[1] - 1e7)
    res = PINV.allocate(demand, prev, dt)
    b = np.array(PINV._pinv)  # 3×2 pseudo-inverse
    u = b @ (np.array(demand) - np.array(PINV._offset))
    assert np.allclose(res.angles, u, rtol=1e-9)
    assert all(ACT.limits.lower[i] < res.angles[i] < ACT.limits.upper[i] for i in range(3))


# ---------------------------------------------------------------- interface and bad input
def test_defaults_serve_the_default_vessel_at_design_speed():
    """ExactAllocator() and GeneticPatternAllocator() use wpc86 at 41 kn (21.09 m/s)."""
    for allocator in (ExactAllocator(), GeneticPatternAllocator(), PseudoInverseAllocator()):
        assert isinstance(allocator, Allocator)
        assert allocator.actuators.speed == pytest.approx(knots_to_ms(41.0))
        assert allocator.actuators.tfoil.x == 32.0 and allocator.actuators.tab.x == -39.0


@pytest.mark.parametrize("allocator", [EXACT, GA, PINV], ids=["exact", "ga", "pinv"])
@pytest.mark.parametrize("demand, previous, dt, field", [
    ((math.nan, 0.0), (0.0, 0.0, 0.0), 0.05, "demand"),
    ((0.0, math.inf), (0.0, 0.0, 0.0), 0.05, "demand"),
    ((0.0, 0.0), (0.0, 0.0, 0.0), 0.0, "dt"),
    ((0.0, 0.0), (0.0, 0.0, 0.0), -0.1, "dt"),
    ((0.0, 0.0), (20 * DEG, 0.0, 0.0), 0.05, "previous.fin"),
    ((0.0, 0.0), (0.0, 0.0, -1 * DEG), 0.05, "previous.tab"),
    ((0.0, 0.0), (0.0, math.nan, 0.0), 0.05, "previous.flap"),
])
def test_bad_input_raises_named_value_error(allocator, demand, previous, dt, field):
    """NaN demand, Δt ≤ 0 and previous angles outside the limits raise ValueError naming the field."""
    with pytest.raises(ValueError) as err:
        allocator.allocate(demand, previous, dt)
    assert isinstance(err.value, InputError)
    assert err.value.field == field


def test_closed_loop_with_servo_stays_feasible():
    """Allocator + servo in a loop (previous = achieved angles) never leaves the limits, and
    with a slowly varying reachable demand the achieved force tracks it after the lag.

    Demand: a 0.5 rad/s sinusoid (well inside the rate authority) around the trim
    (tab 7.5°); after 3 s the servo lag (T = 0.15 s) leaves a force error < 2 % of F_s
    (measured 0.6 %; without tracking the demand swings by 10 %).
    """
    from ridecontrol.actuators import Servo

    servo = Servo.for_actuators(ACT, initial=(0.0, 0.0, 7.5 * DEG))
    trim = ACT.force_moment((0.0, 0.0, 7.5 * DEG))
    dt = 0.05
    errors = []
    for k in range(120):
        t = k * dt
        demand = (trim[0] + 0.1 * ACT.force_scale * math.sin(0.5 * t),
                  trim[1] + 0.05 * ACT.moment_scale * math.sin(0.5 * t + 0.3))
        previous = tuple(float(x) for x in servo.angles)
        res = EXACT.allocate(demand, previous, dt)
        assert ACT.limits.violation(previous, res.angles, dt) <= LIMIT_SLACK
        achieved = servo.step(res.angles, dt)
        assert ACT.limits.violation(previous, tuple(achieved), dt) <= LIMIT_SLACK
        if t > 3.0:
            errors.append(abs(ACT.force_moment(tuple(achieved))[0] - demand[0]) / ACT.force_scale)
    assert max(errors) < 0.02, max(errors)
