"""The clairvoyant limit: QP optimality, the no-actuator case, plant-size independence, replay fidelity."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from ridecontrol.actuators.actuator_set import ActuatorSet
from ridecontrol.actuators.servo import Servo
from ridecontrol.constants import KNOT
from ridecontrol.errors import InputError
from ridecontrol.optimal.actuation import actuation_model, simulate_model
from ridecontrol.optimal.clairvoyant import clairvoyant_limit
from ridecontrol.simulation.scenario import flown_plant
from ridecontrol.optimal.limit import limit_problem, solve_limit, solve_limit_windowed, wave_outputs
from ridecontrol.optimal.objectives import motion_objective
from ridecontrol.optimal.qp import ClarabelSolver, OsqpSolver, QuadraticProgram, kkt_residuals
from ridecontrol.simulation.closedloop import LoopSettings
from ridecontrol.vessel.plant import LinearPlant
from ridecontrol.simulation.scenario import Scenario, wave_forcing
from ridecontrol.vessel.vessel import load_vessel
from ridecontrol.waves.spectra import nato_sea_state


@pytest.fixture(scope="module")
def vessel():
    return load_vessel("wpc86")


@pytest.fixture(scope="module")
def scenario():
    return Scenario(nato_sea_state(5), 41 * KNOT, duration=40.0, seed=3)


def _pieces(vessel, scenario, plant=None):
    plant = plant if plant is not None else flown_plant(vessel.at(scenario.speed), scenario)
    actuators = ActuatorSet.default(speed=scenario.speed, layout=vessel.actuator_layout, rho=vessel.rho)
    loop = LoopSettings()
    model = actuation_model(plant, actuators, dt=scenario.dt, steps=loop.steps_per_control(scenario.dt),
                            time_constant=Servo.for_actuators(actuators).time_constant, rest=loop.rest_angles,
                            x_bow=vessel.x_bow)
    forcing = wave_forcing(vessel.at(scenario.speed), scenario)
    wave = wave_outputs(plant, forcing, scenario.dt, vessel.x_bow)
    mask = (forcing.time >= 5.0).astype(float)
    reference = np.sqrt(np.mean(wave[mask > 0] ** 2, axis=0))
    return model, wave, mask, reference


def test_limit_qp_solution_satisfies_kkt_conditions(vessel, scenario):
    """Clarabel's solution of a 40 s limit QP: every KKT residual (feasibility, stationarity,
    complementarity, multiplier signs; scaled) ≤ 1e-6, and some constraints are active (the check bites)."""
    model, wave, mask, ref = _pieces(vessel, scenario)
    problem = limit_problem(model, wave, motion_objective("pitch", ref), mask)
    sol = ClarabelSolver(tolerance=1e-10).solve(problem.qp)
    res = kkt_residuals(problem.qp, sol.x, sol.y)
    assert res.worst <= 1e-6, res
    inequality = problem.qp.lower != problem.qp.upper
    assert np.sum(np.abs(sol.y[inequality]) > 1e-6 * np.abs(sol.y).max()) > 10  # active limits


def test_kkt_residuals_detect_a_non_optimal_point():
    """A feasible but non-optimal point of a 2-variable QP has a stationarity residual > 0.1."""
    qp = QuadraticProgram(p=sp.csc_matrix(np.eye(2)), q=np.array([-1.0, -1.0]), a=sp.csc_matrix(np.eye(2)),
                          lower=np.array([-np.inf, -np.inf]), upper=np.array([0.5, 2.0]))
    optimum = ClarabelSolver().solve(qp)
    assert np.allclose(optimum.x, [0.5, 1.0], atol=1e-7)
    assert kkt_residuals(qp, optimum.x, optimum.y).worst < 1e-7
    assert kkt_residuals(qp, np.array([0.0, 0.0]), np.zeros(2)).dual > 0.1


def test_osqp_and_clarabel_agree_on_the_limit(vessel, scenario):
    """The two solvers' optimal objectives of the same limit QP agree to 1e-3 (relative)."""
    model, wave, mask, ref = _pieces(vessel, scenario)
    goal = motion_objective("blend", ref)
    a = solve_limit(model, wave, goal, mask, ClarabelSolver())
    b = solve_limit(model, wave, goal, mask, OsqpSolver(tolerance=1e-7))
    assert abs(a.objective - b.objective) <= 1e-3 * a.objective


def test_limit_without_actuators_equals_the_uncontrolled_vessel(vessel, scenario):
    """With B_u = 0 the limit's outputs equal the uncontrolled ones (max difference ≤ 1e-12 of their size)
    and its objective is the uncontrolled one, 1 (normalised), to 1e-9."""
    plant = flown_plant(vessel.at(scenario.speed), scenario)
    idle = LinearPlant(a=plant.a, b_wave=plant.b_wave, b_control=np.zeros_like(plant.b_control))
    model, wave, mask, ref = _pieces(vessel, scenario, idle)
    sol = solve_limit(model, wave, motion_objective("pitch", ref), mask, ClarabelSolver())
    assert np.max(np.abs(sol.outputs - wave)) <= 1e-12 * np.max(np.abs(wave))
    assert sol.objective == pytest.approx(1.0, abs=1e-9)


def _augmented(plant: LinearPlant) -> LinearPlant:
    """The plant with three extra stable states driven by the motions and the control (they do not feed back)."""
    n = plant.n_states
    a = np.zeros((n + 3, n + 3))
    a[:n, :n] = plant.a
    a[n:, n:] = np.diag([-0.5, -2.0, -7.0])
    a[n:, :n] = np.random.default_rng(0).normal(size=(3, n))
    bw = np.vstack([plant.b_wave, np.zeros((3, 2))])
    bu = np.vstack([plant.b_control, np.full((3, 2), 1e-6)])
    return LinearPlant(a=a, b_wave=bw, b_control=bu)


def test_limit_does_not_care_about_the_plant_order(vessel, scenario):
    """A plant with three extra stable states that do not affect the motions gives the same limit: objective
    to 1e-6 (relative) and predicted pitch to 1e-3 of its peak (the angles themselves are not unique to that
    accuracy: the optimum is flat along some directions, held only by the tiny command penalty)."""
    model, wave, mask, ref = _pieces(vessel, scenario)
    goal = motion_objective("pitch", ref)
    base = solve_limit(model, wave, goal, mask, ClarabelSolver(tolerance=1e-10))
    model2, wave2, _, _ = _pieces(vessel, scenario, _augmented(flown_plant(vessel.at(scenario.speed), scenario)))
    assert model2.n_plant == model.n_plant + 3
    big = solve_limit(model2, wave2, goal, mask, ClarabelSolver(tolerance=1e-10))
    assert big.objective == pytest.approx(base.objective, rel=1e-6)
    pitch = base.outputs[:, 1]
    assert np.max(np.abs(big.outputs[:, 1] - pitch)) <= 1e-3 * np.max(np.abs(pitch))


def test_model_outputs_match_the_qp_prediction(vessel, scenario):
    """Running the control-step model forward with the limit's commands reproduces the QP's predicted
    outputs (max difference ≤ 1e-8 of their size): the equality constraints are the model."""
    model, wave, mask, ref = _pieces(vessel, scenario)
    sol = solve_limit(model, wave, motion_objective("bow-acc", ref), mask, ClarabelSolver(tolerance=1e-10))
    _, control = simulate_model(model, sol.commands - model.rest)
    predicted = wave + control[:wave.shape[0]]
    assert np.max(np.abs(predicted - sol.outputs)) <= 1e-8 * np.max(np.abs(sol.outputs))


def test_replay_through_the_simulator_matches_the_limit(vessel, scenario):
    """Replayed through the closed-loop simulator: achieved angles equal the planned ones to 1e-7 rad (the
    servo never saturates), no angle or rate limit is exceeded, and with one lift-correction pass the
    objective is within 1 % of the QP's (RMS within 0.5 %); without it, pitch within 3 %."""
    run = clairvoyant_limit(vessel.at(scenario.speed), scenario, "pitch", ClarabelSolver(), start_time=5.0)
    linear = clairvoyant_limit(vessel.at(scenario.speed), scenario, "pitch", ClarabelSolver(), start_time=5.0,
                               lift_passes=0)
    assert linear.replayed_objective == pytest.approx(linear.solution.objective, rel=0.03)
    ds = run.dataset
    for name in ("fin", "flap", "tab"):
        assert np.max(np.abs(ds[f"planned_{name}_angle"].values - ds[f"{name}_angle"].values)) <= 1e-7
    actuators = ActuatorSet.default(speed=scenario.speed)
    angles = np.stack([ds[n].values for n in ("fin_angle", "flap_angle", "tab_angle")], axis=1)
    assert np.max(actuators.limits.violation(angles[:-1], angles[1:], scenario.dt)) <= 1e-12
    assert run.replayed_objective == pytest.approx(run.solution.objective, rel=0.01)
    assert np.sqrt(run.replayed_objective / run.solution.objective) == pytest.approx(1.0, abs=0.005)


def test_unknown_objective_is_an_input_error():
    """An objective outside the allowed names raises InputError naming the field and the allowed values."""
    with pytest.raises(InputError, match="objective.*pitch, heave, bow-acc, blend"):
        motion_objective("roll", np.ones(5))


def test_windows_with_long_preview_reproduce_the_whole_record_limit(vessel, scenario):
    """Receding 10 s windows with 15 s preview give the whole-record objective to 1e-4 (relative); with a
    0.2 s preview (the end of each window decided almost blind) the objective is worse, by less than 5 %."""
    model, wave, mask, ref = _pieces(vessel, scenario)
    goal = motion_objective("pitch", ref)
    full = solve_limit(model, wave, goal, mask, ClarabelSolver())
    long = solve_limit_windowed(model, wave, goal, mask, ClarabelSolver(), 10.0, 15.0)
    short = solve_limit_windowed(model, wave, goal, mask, ClarabelSolver(), 10.0, 0.2)
    assert long.objective == pytest.approx(full.objective, rel=1e-4)
    assert full.objective < short.objective < 1.05 * full.objective
