"""The MPC ride controller: LQ equivalence, plant-order independence, the disturbance model, limits in the loop."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are, solve_discrete_lyapunov

from ridecontrol.actuators.actuator_set import ActuatorSet
from ridecontrol.actuators.servo import Servo
from ridecontrol.constants import KNOT
from ridecontrol.design.case import design_case
from ridecontrol.design.mpc_design import design_mpc
from ridecontrol.errors import InputError
from ridecontrol.optimal.actuation import actuation_model
from ridecontrol.optimal.estimator import disturbance_model
from ridecontrol.optimal.mpc import MpcSettings, block_lengths, mpc_problem, prediction
from ridecontrol.optimal.objectives import motion_objective
from ridecontrol.simulation.closedloop import LoopSettings
from ridecontrol.vessel.plant import LinearPlant
from ridecontrol.simulation.scenario import Scenario
from ridecontrol.study.evaluation import AllocatorChoice, ALLOCATORS, run_controller, summarise
from ridecontrol.vessel.vessel import load_vessel
from ridecontrol.waves.spectra import nato_sea_state

SPEED = 41 * KNOT


@pytest.fixture(scope="module")
def vessel():
    return load_vessel("wpc86")


@pytest.fixture(scope="module")
def case(vessel):
    sea = nato_sea_state(5)
    return design_case(vessel.at(SPEED), sea.hs, sea.tp, sea_state_number=5)


def _unit_model(vessel, plant):
    actuators = ActuatorSet.default(speed=SPEED, layout=vessel.actuator_layout, rho=vessel.rho)
    loop = LoopSettings()
    return actuation_model(plant, actuators, dt=0.01, steps=5, time_constant=Servo.for_actuators(actuators).time_constant,
                           rest=loop.rest_angles, x_bow=vessel.x_bow)


def _lq_problem(vessel, case, horizon):
    """The test's model, objective, penalty and QP (one-step blocks, ``horizon`` [s])."""
    plant = LinearPlant.from_coefficients(case.coefficients)
    model = _unit_model(vessel, plant)
    dist = disturbance_model(case.band.centre, case.band.damping, case.band.amplitude, 0.5, (0.01, np.radians(0.05)),
                             model.control_dt)
    goal = motion_objective("blend", np.array([0.7, 0.026, 2.4, 0.1, 4.7]))
    penalty = 2.0
    lengths = block_lengths(MpcSettings(horizon=horizon, block=1), model.control_dt)
    problem = mpc_problem(prediction({1: model}, lengths, dist, vessel.x_bow), goal, model, np.ones(3), penalty)
    return model, goal, penalty, problem


def _stage_cost(model, goal, penalty):
    """``q, r, cross`` of the stage cost ``h yᵀWy + ρh |u − δ̃|²``, ``y = M_0 s`` (``sᵀq s + uᵀr u + 2 sᵀcross u``)."""
    h = model.control_dt
    out0 = model.m_out[0]
    sel = np.zeros((3, model.n_states))
    sel[:, model.n_plant:] = np.eye(3)
    q = h * out0.T @ np.diag(goal.weights) @ out0 + penalty * h * sel.T @ sel
    return q, penalty * h * np.eye(3), -penalty * h * sel.T


def test_mpc_qp_is_the_summed_stage_cost(vessel, case):
    """For one-step blocks over 4 control steps, ``½UᵀPU + (G_s s₀)ᵀU`` of the QP differs between two random
    command sequences by exactly what the stage cost ``h yᵀWy + ρh|u − δ̃|²`` (``y = M_0 s``, sampled at the
    start of each step) summed along the simulated trajectory does, to 1e-9 relative."""
    model, goal, penalty, problem = _lq_problem(vessel, case, 4 * 0.05)
    q, r, cross = _stage_cost(model, goal, penalty)
    rng = np.random.default_rng(5)
    s0 = rng.normal(size=model.n_states) * 0.02

    def summed(u):
        s, total = s0, 0.0
        for c in u.reshape(-1, 3):
            total += s @ q @ s + c @ r @ c + 2.0 * s @ cross @ c
            s = model.f @ s + model.e @ c
        return total

    def qp(u):
        return 0.5 * u @ problem.p.toarray() @ u + (problem.q_state @ s0) @ u

    u1, u2 = rng.normal(size=(2, problem.p.shape[0])) * 0.05
    assert qp(u1) - qp(u2) == pytest.approx(summed(u1) - summed(u2), rel=1e-9)


def test_unconstrained_long_horizon_mpc_is_the_lq_regulator(vessel, case):
    """With one-step blocks, a 25 s horizon and no active constraint, the MPC's first command for a random
    state equals, to 1e-6 relative, the infinite-horizon LQ regulator of the QP's stage cost
    ``h yᵀWy + ρh|u − δ̃|²``.

    The fin and the flap lift at the same place, so the linearised lift ``G`` has a null direction ``n``
    of the angles. Along it the motions see nothing and the optimum is ``u_n = δ̃_n`` (zero cost); that
    leaves an undetectable mode on the unit circle, so the full DARE has no stabilising solution (scipy
    returns a matrix that does not satisfy it). The problem separates exactly (the servo is isotropic,
    the penalty is ``ρh I``): the regulator is the DARE solved on the plant and the angles in ``G``'s row
    space, plus ``u_n = δ̃_n``. The test checks the separation (``δ̃_n`` drives nothing else, 1e-12) and
    the reduced DARE's residual (1e-9) before comparing the commands.
    """
    model, goal, penalty, problem = _lq_problem(vessel, case, 25.0)
    s0 = np.random.default_rng(4).normal(size=model.n_states) * np.r_[0.3, 0.01, 0.3, 0.01, 0.02, 0.02, 0.02]
    u_mpc = -np.linalg.solve(problem.p.toarray(), problem.q_state @ s0)[:3]  # no constraints: P U = −q
    q, r, cross = _stage_cost(model, goal, penalty)
    _, singular, vt = np.linalg.svd(model.jacobian)
    rank = int(np.sum(singular > 1e-12 * singular[0]))
    basis = vt.T  # angle coordinates: row space of G (first `rank`), then its null space
    np_, ns = model.n_plant, model.n_states
    t = np.eye(ns)
    t[np_:, np_:] = basis
    f, e, q, cross = t.T @ model.f @ t, t.T @ model.e @ basis, t.T @ q @ t, t.T @ cross @ basis
    r = basis.T @ r @ basis
    keep = np_ + rank
    assert np.abs(f[:keep, keep:]).max(initial=0.0) <= 1e-12 * np.max(np.abs(f))
    assert np.abs(e[:keep, rank:]).max(initial=0.0) <= 1e-12 * np.max(np.abs(e))
    fr, er, qr, rr, sr = f[:keep, :keep], e[:keep, :rank], q[:keep, :keep], r[:rank, :rank], cross[:keep, :rank]
    p = solve_discrete_are(fr, er, qr, rr, s=sr)
    gain = np.linalg.solve(rr + er.T @ p @ er, er.T @ p @ fr + sr.T)
    residual = fr.T @ p @ fr - p - (fr.T @ p @ er + sr) @ gain + qr
    assert np.linalg.norm(residual) <= 1e-9 * np.linalg.norm(p)
    z0 = t.T @ s0
    u_lq = basis @ np.concatenate([-gain @ z0[:keep], z0[keep:]])
    assert np.linalg.norm(u_mpc - u_lq) <= 1e-6 * np.linalg.norm(u_lq)


def test_disturbance_model_has_the_design_sea_variance(case):
    """The stationary variance of the discrete disturbance model's heave and pitch is (a/2)² of the design
    band (a = significant amplitude), to 1e-6 relative."""
    dist = disturbance_model(case.band.centre, case.band.damping, case.band.amplitude, 0.5, (0.01, np.radians(0.05)), 0.05)
    cov = solve_discrete_lyapunov(dist.phi, dist.process)
    variance = np.diag(dist.c_motion @ cov @ dist.c_motion.T)
    assert variance == pytest.approx((case.band.amplitude / 2) ** 2, rel=1e-6)


def _augmented(plant: LinearPlant) -> LinearPlant:
    n = plant.n_states
    a = np.zeros((n + 2, n + 2))
    a[:n, :n] = plant.a
    a[n:, n:] = np.diag([-1.0, -4.0])
    a[n:, :n] = 0.3
    return LinearPlant(a=a, b_wave=np.vstack([plant.b_wave, np.zeros((2, 2))]),
                       b_control=np.vstack([plant.b_control, np.full((2, 2), 1e-7)]))


def test_mpc_does_not_care_about_the_plant_order(vessel, case):
    """An MPC on the plant augmented with two stable states that do not affect the motions commands the same
    angles for the same measurements (40 steps of a synthetic record) to 1e-6 rad."""
    sea = nato_sea_state(5)
    base = design_mpc(vessel, SPEED, sea, plant=LinearPlant.from_coefficients(case.coefficients))
    big = design_mpc(vessel, SPEED, sea, plant=_augmented(LinearPlant.from_coefficients(case.coefficients)))
    assert big.model.n_plant == base.model.n_plant + 2
    t = np.arange(40) * 0.05
    rest = LoopSettings().rest_angles
    for k in range(40):
        y = np.array([0.8 * np.sin(1.6 * t[k]), 0.03 * np.sin(1.9 * t[k] + 0.5)])
        _, a = base.decide(y, rest)
        _, b = big.decide(y, rest)
        assert np.max(np.abs(np.array(a.angles) - np.array(b.angles))) <= 1e-6


def test_mpc_in_the_loop_respects_every_limit_and_reduces_pitch(vessel):
    """60 s at SSN 5, 41 kn with sensor noise: no angle or rate limit exceeded (≤ 1e-12 rad), the tab never
    below 0°, no clipped command, and RMS pitch at least 20 % below the uncontrolled run."""
    sea = nato_sea_state(5)
    scenario = Scenario(sea, SPEED, duration=60.0, seed=2)
    settings = LoopSettings(heave_noise=0.01, pitch_noise=np.radians(0.05), noise_seed=2)
    mpc = design_mpc(vessel, SPEED, sea)
    run = run_controller(vessel.at(scenario.speed), scenario, mpc, AllocatorChoice(ALLOCATORS["exact"]), settings)
    none = run_controller(vessel.at(scenario.speed), scenario, None, AllocatorChoice(ALLOCATORS["exact"]), settings)
    s, s0 = summarise(run.dataset, 10.0), summarise(none.dataset, 10.0)
    assert s["limit_violation"] == 0.0
    assert float(run.dataset["tab_angle"].min()) >= 0.0
    assert run.dataset.attrs["unreachable_steps"] == 0
    assert run.dataset.attrs["controller_kind"] == "mpc"
    assert s["rms_pitch"] <= 0.8 * s0["rms_pitch"]


def test_mpc_refuses_another_control_step(vessel):
    """An MPC built for 20 Hz refuses a 10 Hz loop with an InputError naming control_dt."""
    mpc = design_mpc(vessel, SPEED, nato_sea_state(5), settings=MpcSettings(horizon=2.0))
    with pytest.raises(InputError, match="control_dt"):
        mpc.reset(0.1)


def test_bad_mpc_settings_are_input_errors():
    """Horizon ≤ 0 and a fractional block are refused with InputError naming the field."""
    with pytest.raises(InputError, match="horizon"):
        MpcSettings(horizon=0.0)
    with pytest.raises(InputError, match="block"):
        MpcSettings(block=1.5)


def test_mpc_design_file_round_trip_and_dispatch(tmp_path):
    """An MpcDesign saved and read back is equal (speed, sea, tuning); load_any_controller returns it for an MPC
    file and a LinearController for a PD file; a non-controller file is a DataFileError."""
    from ridecontrol.design.mpc_file import MpcDesign, load_any_controller
    from ridecontrol.design.pid import pid_controller
    from ridecontrol.errors import DataFileError
    from ridecontrol.io import write_netcdf
    import xarray as xr

    design = MpcDesign(name="x-mpc", speed=SPEED, sea_state=nato_sea_state(5),
                       settings=MpcSettings(objective="blend", horizon=6.0, block=4, command_penalty=0.5))
    design.save(tmp_path / "m.nc")
    assert load_any_controller(tmp_path / "m.nc") == design
    pid_controller([1e6, 1e8], [1e5, 1e7], 0.1).save(tmp_path / "pd.nc")
    assert load_any_controller(tmp_path / "pd.nc").kind == "pd"
    write_netcdf(xr.Dataset(attrs={"format": "something else"}), tmp_path / "other.nc")
    with pytest.raises(DataFileError):
        load_any_controller(tmp_path / "other.nc")
