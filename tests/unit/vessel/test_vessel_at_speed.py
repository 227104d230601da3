"""The vessel at one speed (issue 21 item 1): built once per run, its speed-dependent parts computed once."""

import pickle

import numpy as np
import pytest

from ridecontrol import load_vessel
from ridecontrol.actuators.actuator_set import ActuatorSet
from ridecontrol.design.pid import pid_controller
from ridecontrol.errors import InputError
from ridecontrol.simulation.scenario import Scenario, flown_plant, memory_plant
from ridecontrol.study.evaluation import ALLOCATORS, AllocatorChoice, run_controller
from ridecontrol.vessel import appendages
from ridecontrol.vessel.plant import LinearPlant
from ridecontrol.vessel.vessel import Vessel, VesselAtSpeed
from ridecontrol.waves import nato_sea_state

SPEED = 21.093  # 41 kn, a stored speed of wpc86


@pytest.fixture(scope="module")
def wpc86() -> Vessel:
    return load_vessel("wpc86")


def _counting(monkeypatch, cls, counts: dict, key: str) -> None:
    """Count the constructions of a frozen dataclass through its ``__post_init__`` (every path builds one)."""
    original = cls.__post_init__

    def counted(self):
        counts[key] += 1
        original(self)

    monkeypatch.setattr(cls, "__post_init__", counted)


def test_one_pd_run_builds_the_vessel_at_speed_once_and_the_actuator_set_once(wpc86, monkeypatch):
    # A PD run on wpc86 (memory plant, 20 s record): the vessel at the scenario's speed is built once by the
    # caller and passed down; every actuator model, foil damper, the plant and the forcing come from it, so
    # ActuatorSet is built once, the foil dampers b = n ½ρ A C_Lα U are computed once and the fluid-memory
    # plant (Cummins' equation, VesselAtSpeed.memory_plant) is assembled once, also when asked again after the
    # run (counts exact).
    counts = {"vessel_at_speed": 0, "actuator_set": 0, "dampers": 0, "memory_plant": 0}
    _counting(monkeypatch, VesselAtSpeed, counts, "vessel_at_speed")
    _counting(monkeypatch, ActuatorSet, counts, "actuator_set")
    fluid_memory = LinearPlant.fluid_memory

    def counted_fluid_memory(*args, **kwargs):
        counts["memory_plant"] += 1
        return fluid_memory(*args, **kwargs)

    monkeypatch.setattr(LinearPlant, "fluid_memory", counted_fluid_memory)
    dampers = appendages.actuator_group_dampers

    def counted_dampers(*args):
        counts["dampers"] += 1
        return dampers(*args)

    monkeypatch.setattr("ridecontrol.vessel.vessel.actuator_group_dampers", counted_dampers)
    monkeypatch.setattr(appendages, "foil_group_dampers", lambda *a: pytest.fail("dampers rebuilt from a layout"))
    scenario = Scenario(nato_sea_state(5), SPEED, duration=20.0, seed=1)
    pd = pid_controller([1e6, 1e8], [1e5, 1e7], 0.1)
    at_speed = wpc86.at(scenario.speed)
    run = run_controller(at_speed, scenario, pd, AllocatorChoice(ALLOCATORS["exact"]))
    assert run.dataset.attrs["plant"] == "memory"
    assert flown_plant(at_speed, scenario) is at_speed.memory_plant is memory_plant(at_speed)
    assert counts == {"vessel_at_speed": 1, "actuator_set": 1, "dampers": 1, "memory_plant": 1}


def test_vessel_at_speed_checks_the_speed_once_against_the_data(wpc86):
    # The speed must lie inside the data's [min, max] forward speed (to 1e-9 relative); the error names the field.
    lo, hi = wpc86.speed_range
    assert wpc86.at(hi).speed == hi
    with pytest.raises(InputError, match="cases"):
        wpc86.at(hi * 1.01, field="cases")
    with pytest.raises(InputError):
        wpc86.at(lo - 1.0)


def test_vessel_at_speed_pickles_with_what_it_has_computed(wpc86):
    # Studies ship it to process-pool and Dask workers: the copy gives bit-identical coefficients, excitation
    # and memory plant (exact equality), and keeps the fits and the plant it had already made.
    at = wpc86.at(SPEED)
    _ = at.radiation_model, at.actuators, at.memory_plant
    copy = pickle.loads(pickle.dumps(at))
    assert all(name in vars(copy) for name in ("radiation_model", "actuators", "memory_plant"))
    omega = np.linspace(0.3, 2.0, 7)
    np.testing.assert_array_equal(copy.coefficients(1.5).damping, at.coefficients(1.5).damping)
    np.testing.assert_array_equal(copy.excitation(omega), at.excitation(omega))
    np.testing.assert_array_equal(memory_plant(copy).a, memory_plant(at).a)


def test_a_scenario_at_another_speed_is_refused(wpc86):
    # The vessel's speed and the scenario's are one speed: a pair that disagrees is an InputError, not a silent mix.
    scenario = Scenario(nato_sea_state(5), SPEED, duration=10.0)
    with pytest.raises(InputError, match="vessel.at"):
        run_controller(wpc86.at(15.0), scenario, None, AllocatorChoice(ALLOCATORS["exact"]))


def test_coefficient_containers_carry_their_degrees_of_freedom(wpc86):
    # The containers name their dofs (default heave, pitch): a three-dof set is data of the same container, and
    # its paper-eq.-5 matrices are [[-A1⁻¹B, -A1⁻¹C], [I, 0]] at size 2n (exact); a matrix of the wrong size is refused.
    from ridecontrol.model.coefficients import HeavePitchCoefficients, state_space_matrices

    nominal = wpc86.at(SPEED).coefficients(1.5)
    assert nominal.dofs == ("heave", "pitch") and LinearPlant.from_coefficients(nominal).dofs == nominal.dofs
    m, a, b, c = (np.diag([1.0, 2.0, 4.0]), np.eye(3), np.diag([0.5, 0.25, 1.0]), np.diag([3.0, 5.0, 7.0]))
    three = HeavePitchCoefficients(m, a, b, c, encounter_omega=1.0, speed=0.0, dofs=("heave", "roll", "pitch"))
    state, b_wave, _ = state_space_matrices(three)
    inv = np.linalg.inv(m + a)
    np.testing.assert_array_equal(state, np.block([[-inv @ b, -inv @ c], [np.eye(3), np.zeros((3, 3))]]))
    np.testing.assert_array_equal(b_wave, np.vstack([inv, np.zeros((3, 3))]))
    with pytest.raises(ValueError, match="3x3"):
        HeavePitchCoefficients(np.eye(2), a, b, c, encounter_omega=1.0, speed=0.0, dofs=("heave", "roll", "pitch"))
