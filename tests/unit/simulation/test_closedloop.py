"""Closed-loop simulation: loop mechanics, limits, reproducibility (issue 5 item 1)."""

import dataclasses

import control
import numpy as np
import pytest

from ridecontrol.actuators.actuator_set import ActuatorSet
from ridecontrol.actuators.servo import Servo, servo_step
from ridecontrol.allocation.exact import ExactAllocator
from ridecontrol.controller import LinearController
from ridecontrol.errors import UnstableSystemError
from ridecontrol.simulation.closedloop import LoopSettings, scalar_servo_stepper, simulate_closed_loop
from ridecontrol.simulation.scenario import Scenario
from ridecontrol.vessel.vessel import Vessel
from ridecontrol.waves import nato_sea_state

SPEED = 21.09


@pytest.fixture(scope="module")
def vessel(synthetic_hydro):
    return Vessel("synthetic", synthetic_hydro)


@pytest.fixture(scope="module")
def actuators():
    return ActuatorSet.default(speed=SPEED)


def pd_controller(kp3, kd3, kp5, kd5, name="pd-test"):
    s = control.tf("s")
    k = control.append(control.tf(-kp3 - kd3 * s / (0.05 * s + 1)), control.tf(-kp5 - kd5 * s / (0.05 * s + 1)))
    return LinearController(control.ss(k), name, "pd")


def run(vessel, actuators, controller, duration=120.0, seed=2, **settings):
    scenario = Scenario(nato_sea_state(5), SPEED, duration=duration, seed=seed, dt=0.01)
    # The analytic fixture's A(ω), B(ω) are not causal (no fluid-memory fit): the loop mechanics are tested on the
    # constant plant here, and on the wpc86 fluid-memory plant below.
    return simulate_closed_loop(vessel.at(scenario.speed), scenario, controller, ExactAllocator(actuators=actuators),
                                Servo.for_actuators(actuators), settings=LoopSettings(**settings),
                                plant="constant").dataset


def test_zero_gain_controller_reproduces_open_loop(vessel, actuators):
    # Superposition (paper eq. 6): with K = 0 the actuators stay at rest and the motion is the open-loop one (exact).
    zero = LinearController(control.ss([], [], [], np.zeros((2, 2))), "zero", "pd")
    closed = run(vessel, actuators, zero)
    scenario = Scenario(nato_sea_state(5), SPEED, duration=120.0, seed=2, dt=0.01)
    open_ = simulate_closed_loop(vessel.at(scenario.speed), scenario, None, None, None, plant="constant").dataset
    np.testing.assert_allclose(closed["heave"], open_["heave"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(closed["pitch"], open_["pitch"], rtol=0, atol=1e-14)
    assert float(np.abs(closed["achieved_force"]).max()) < 1e-6
    assert float(closed["driving_energy"][-1]) == pytest.approx(0.0, abs=1e-6)


def test_aggressive_controller_never_exceeds_angle_or_rate_limits(vessel, actuators):
    # Achieved angles stay in [lower, upper] and move at most rate·dt per integration step (1e-12 rad slack).
    ds = run(vessel, actuators, pd_controller(5e6, 5e6, 5e8, 5e8))
    lim = actuators.limits
    for i, name in enumerate(("fin_angle", "flap_angle", "tab_angle")):
        a = ds[name].values
        assert a.min() >= lim.lower[i] - 1e-12 and a.max() <= lim.upper[i] + 1e-12, name
        assert np.abs(np.diff(a)).max() <= lim.rate[i] * 0.01 + 1e-12, name


def test_moderate_pd_reduces_motions_and_forces_follow_demand(vessel, actuators):
    # A damping controller within actuator authority and rates lowers RMS heave and pitch, and the achieved force
    # and moment track the demand (correlation > 0.9; the servo lag of 0.15 s is short against the ~4 s
    # encounter period).
    ds = run(vessel, actuators, pd_controller(0.0, 1e5, 0.0, 1e7), duration=600.0)
    scenario = Scenario(nato_sea_state(5), SPEED, duration=600.0, seed=2, dt=0.01)
    open_ = simulate_closed_loop(vessel.at(scenario.speed), scenario, None, None, None, plant="constant").dataset
    assert float(ds["pitch"].std()) < float(open_["pitch"].std())
    assert float(ds["heave"].std()) < float(open_["heave"].std())
    assert np.corrcoef(ds["demanded_moment"], ds["achieved_moment"])[0, 1] > 0.9
    assert np.corrcoef(ds["demanded_force"], ds["achieved_force"])[0, 1] > 0.9


def test_same_seed_identical_dataset(vessel, actuators):
    a = run(vessel, actuators, pd_controller(1e5, 2e5, 1e7, 2e7), duration=60.0, heave_noise=0.01, noise_seed=4)
    b = run(vessel, actuators, pd_controller(1e5, 2e5, 1e7, 2e7), duration=60.0, heave_noise=0.01, noise_seed=4)
    assert a.identical(b)


def test_unstable_loop_is_refused(vessel, actuators):
    # Positive feedback of heave with a huge gain destabilises the linear loop: refused before simulating.
    with pytest.raises(UnstableSystemError, match="unstable"):
        run(vessel, actuators, pd_controller(-1e9, 0.0, 0.0, 0.0), duration=10.0)


def test_scalar_servo_matches_vectorised_servo(actuators):
    # The simulator's scalar servo is the same law as ridecontrol.actuators.servo.servo_step (1e-15).
    servo = Servo.for_actuators(actuators)
    step = scalar_servo_stepper(servo, 0.01)
    rng = np.random.default_rng(0)
    current = (0.0, 0.0, 0.1)
    for _ in range(200):
        commanded = tuple(rng.uniform(-0.4, 0.4, 3))
        expected = servo_step(np.array(current), np.array(commanded), 0.01, servo.time_constant, servo.limits)
        current = step(current, commanded)
        np.testing.assert_allclose(current, expected, atol=1e-15)


def test_lifted_control_period_equals_step_by_step_zero_order_hold():
    # Identity: x[k+m] = Φᵐ x[k] + Σ_i Φ^{m−1−i} Γ f[k+i] is m steps of x ← Φ x + Γ f (1e-12).
    from ridecontrol.simulation.closedloop import _lifted

    rng = np.random.default_rng(3)
    phi, gamma = rng.normal(size=(6, 6)) * 0.3, rng.normal(size=(6, 2))
    x0, forces = rng.normal(size=6), rng.normal(size=(5, 2))
    x = x0.copy()
    for f in forces:
        x = phi @ x + gamma @ f
    lift_phi, lift_gamma = _lifted(phi, gamma, 5)
    np.testing.assert_allclose(lift_phi @ x0 + lift_gamma @ forces.ravel(), x, atol=1e-12)


def test_zero_gain_controller_reproduces_open_loop_on_the_memory_plant():
    # Superposition on the wpc86 fluid-memory plant (20 radiation states at 41 kn): K = 0 gives the open-loop motion
    # (1e-12 m, 1e-14 rad) and the actuators stay at rest.
    from ridecontrol import load_vessel

    wpc = load_vessel("wpc86")
    act = ActuatorSet.default(speed=21.093, layout=wpc.actuator_layout)
    zero = LinearController(control.ss([], [], [], np.zeros((2, 2))), "zero", "pd")
    scenario = Scenario(nato_sea_state(5), 21.093, duration=60.0, seed=2, dt=0.01)
    closed = simulate_closed_loop(wpc.at(scenario.speed), scenario, zero, ExactAllocator(actuators=act),
                                  Servo.for_actuators(act)).dataset
    open_ = simulate_closed_loop(wpc.at(scenario.speed), scenario, None, None, None).dataset
    assert closed.attrs["plant"] == "memory"
    np.testing.assert_allclose(closed["heave"], open_["heave"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(closed["pitch"], open_["pitch"], rtol=0, atol=1e-14)
    assert float(np.abs(closed["achieved_force"]).max()) < 1e-6


def test_record_carries_the_limits_it_was_flown_against(vessel):
    # A user vessel's actuators are not wpc86's: the record keeps its own (fin, flap, tab) limits and the summary's
    # limit check reads them. With rates of 30 °/s an aggressive PD moves faster than wpc86's 13.5 °/s, which the
    # record's own limits allow (excess exactly 0) while wpc86's would not.
    from ridecontrol.actuators.actuator_set import ActuatorLimits
    from ridecontrol.simulation.closedloop import limits_of_record
    from ridecontrol.study.evaluation import summarise

    fast = ActuatorSet.default(speed=SPEED)
    fast = dataclasses.replace(fast, limits=ActuatorLimits(rate=(np.radians(30.0),) * 3))
    ds = run(vessel, fast, pd_controller(5e6, 5e6, 5e8, 5e8), duration=60.0)
    assert limits_of_record(ds) == fast.limits
    assert summarise(ds)["limit_violation"] == 0.0
    assert summarise(ds, actuators=ActuatorSet.default(speed=SPEED))["limit_violation"] > np.radians(0.1) * 0.01
    scenario = Scenario(nato_sea_state(5), SPEED, duration=60.0, seed=2, dt=0.01)
    open_ = simulate_closed_loop(vessel.at(scenario.speed), scenario, None, None, None, plant="constant")
    assert limits_of_record(open_.dataset) is None
