"""The clairvoyant limit of one seeded record, end to end: solve, replay through the simulator, check.

:func:`clairvoyant_limit` builds the control-step model of the plant the
simulator flies, solves the limit's QP for the record, and replays the optimal
commanded angles through :func:`ridecontrol.simulation.closedloop.simulate_closed_loop`
(servo saturation, full lift curves, the simulator's own integration). The
result carries the replayed dataset (like ``simulate``'s), the QP's prediction
and the gap between the two (the lift linearisation error).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..actuators.actuator_set import ActuatorSet
from ..actuators.servo import Servo
from ..simulation.closedloop import LoopSettings, simulate_closed_loop
from ..simulation.discretisation import FirstOrderHold, propagate_linear, zero_order_hold
from ..vessel.plant import LinearPlant
from ..simulation.scenario import Scenario, check_scenario_speed, flown_plant, wave_forcing
from ..vessel.vessel import VesselAtSpeed
from .actuation import actuation_model
from .limit import LimitSolution, motion_outputs, solve_limit, solve_limit_windowed, wave_outputs
from .objectives import MotionObjective, motion_objective, output_records
from .qp import QPSolver
from .replay import ScheduleAllocator, schedule_controller

__all__ = ["TFOIL_LINEAR_RANGE", "LimitRun", "clairvoyant_limit", "force_response"]


TFOIL_LINEAR_RANGE: float = math.radians(15.0)
"""Default cap on the T-foil's effective angle ``fin + τ·flap`` in the limit [rad]: the fin's own travel,
over which the linearised lift is fitted (within ~1 %); fin and flap together could reach ±24°, where
the NACA 2412 T-foil nears stall, the lift flattens, and a QP on the linear lift chases lift that is not
there (the 30-minute bow-acceleration limit replayed 53 % above its prediction without the cap)."""


@dataclass(frozen=True)
class LimitRun:
    """A solved and replayed limit.

    Parameters
    ----------
    dataset : xarray.Dataset
        The replay through the simulator, with the limit's figures in its attributes.
    solution : LimitSolution
        The QP's solution and prediction.
    objective : MotionObjective
        The objective minimised.
    replayed_objective : float
        The objective of the replayed record.
    reference_rms : ndarray
        Uncontrolled RMS of each objective output on the record.
    linearisation_error : float
        RMS of (full-lift − linearised-lift) force of the replayed angles over
        the RMS of the full-lift force (heave force; moment likewise in the attrs).
    """

    dataset: xr.Dataset
    solution: LimitSolution
    objective: MotionObjective
    replayed_objective: float
    reference_rms: np.ndarray
    linearisation_error: float


def clairvoyant_limit(vessel_at_speed: VesselAtSpeed, scenario: Scenario, objective: str, solver: QPSolver, *,
                      settings: LoopSettings = LoopSettings(), start_time: float = 30.0,
                      plant: LinearPlant | None = None, plant_kind: str | LinearPlant = "memory",
                      window: tuple[float, float] | None = None,
                      lift_passes: int = 1, effective_angle_limit: float | None = TFOIL_LINEAR_RANGE) -> LimitRun:
    """The best any controller could do on this record with these actuators, replayed through the simulator.

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The vessel at the scenario's speed (``vessel.at(scenario.speed)``), with its actuators.
    scenario : Scenario
        Sea, speed, record, seed and integration step.
    objective : str
        ``"pitch"``, ``"heave"``, ``"bow-acc"`` or ``"blend"``.
    solver : QPSolver
        QP solver.
    settings : LoopSettings
        Control step and rest angles (noise is irrelevant: the limit knows the sea).
    start_time : float
        Samples before this time [s] do not count (as in the study statistics).
    plant : LinearPlant, optional
        Plant to optimise on (default :func:`flown_plant` of ``plant_kind``, or ``plant_kind`` itself
        if it is a plant); the replay flies ``plant_kind``.
    plant_kind : str or LinearPlant
        The simulator's time-domain plant, ``"memory"`` (default, as ``simulate``) or ``"constant"``,
        or a plant object (e.g. a Monte Carlo sample's perturbed vessel): the plant the controllers
        being compared fly.
    window : (float, float), optional
        ``(kept, preview)`` seconds: solve in receding windows with this preview
        (:func:`~ridecontrol.optimal.limit.solve_limit_windowed`); default one QP over the whole record.
    lift_passes : int
        Re-solves with the full lift curves' residual along the previous solution added as a
        known force (a fixed-point correction of the linearised lift; 0 = linear lift only).
    effective_angle_limit : float or None
        Keep ``|fin + τ·flap|`` within this [rad] (default :data:`TFOIL_LINEAR_RANGE`); None: only the
        fin and flap limits (up to ±24°, where the T-foil nears stall and the linear lift is wrong).

    Returns
    -------
    LimitRun
        The limit.
    """
    x_bow = vessel_at_speed.vessel.x_bow
    if plant is None:
        plant = plant_kind if isinstance(plant_kind, LinearPlant) else flown_plant(vessel_at_speed, scenario,
                                                                                   plant_kind)
    actuators = check_scenario_speed(vessel_at_speed, scenario).actuators
    servo = Servo.for_actuators(actuators)
    model = actuation_model(plant, actuators, dt=scenario.dt, steps=settings.steps_per_control(scenario.dt),
                            time_constant=servo.time_constant, rest=settings.rest_angles, x_bow=x_bow)
    forcing = wave_forcing(vessel_at_speed, scenario)
    wave = wave_outputs(plant, forcing, scenario.dt, x_bow)
    mask = (forcing.time >= start_time).astype(float)
    reference = np.sqrt(np.mean(wave[mask > 0] ** 2, axis=0))
    goal = motion_objective(objective, reference)
    cap = None if effective_angle_limit is None else (actuators.tau, float(effective_angle_limit))
    solve = (lambda known: solve_limit(model, known, goal, mask, solver, effective_cap=cap)) if window is None \
        else (lambda known: solve_limit_windowed(model, known, goal, mask, solver, *window, effective_cap=cap))
    solution = solve(wave)
    seconds, cpu = solution.seconds, solution.cpu_seconds
    for _ in range(lift_passes):
        # The full lift curves' departure from the linear model along the last solution, as a known input.
        residual = _lift_residual(actuators, model, solution.achieved_angles, settings.rest_angles)
        solution = solve(wave + force_response(plant, residual, scenario.dt, x_bow))
        seconds, cpu = seconds + solution.seconds, cpu + solution.cpu_seconds
    solution = dataclasses.replace(solution, seconds=seconds, cpu_seconds=cpu)
    run = simulate_closed_loop(vessel_at_speed, scenario, schedule_controller(f"limit-{objective}"),
                               ScheduleAllocator(actuators, solution.commands), Servo.for_actuators(actuators),
                               settings=settings, plant=plant_kind)
    ds = run.dataset
    replayed = goal.value(output_records(ds)[mask > 0])
    errors = _linearisation_error(ds, model.jacobian, settings.rest_angles)
    ds = _annotate(ds, solution, goal, replayed, errors, start_time)
    ds.attrs["limit_effective_angle_limit"] = -1.0 if effective_angle_limit is None else float(effective_angle_limit)
    ds.attrs["limit_preview"] = ("whole record (one QP)" if window is None
                                 else f"windows of {window[0]:g} s with {window[1]:g} s preview")
    return LimitRun(dataset=ds, solution=solution, objective=goal, replayed_objective=replayed,
                    reference_rms=reference, linearisation_error=errors[0])


def _lift_residual(actuators: ActuatorSet, model, angles: np.ndarray, rest) -> np.ndarray:
    """Full-lift minus linearised-lift force and moment of achieved angles, shape (n, 2)."""
    full = np.asarray(actuators.force_moment(angles)) - np.array(actuators.force_moment_of(*rest))
    return full - (angles - np.asarray(rest)) @ model.jacobian.T


def force_response(plant: LinearPlant, force: np.ndarray, dt: float, x_bow: float) -> np.ndarray:
    """Objective outputs of the plant driven from rest by a control force held over each step (the simulator's ZOH).

    Parameters
    ----------
    plant : LinearPlant
        Vessel dynamics (its control input is used).
    force : ndarray, shape (n, 2)
        Control force [N] and moment [N m] at each integration step, held over the step.
    dt : float
        Integration step [s].
    x_bow : float
        Position [m] of the bow acceleration output.

    Returns
    -------
    ndarray, shape (n, len(OUTPUTS))
        Heave, pitch, heave/pitch acceleration, bow acceleration.
    """
    phi, gamma = zero_order_hold(plant.a, plant.b_control, dt)
    hold = FirstOrderHold(phi=phi, gamma0=gamma, gamma1=np.zeros_like(gamma), dt=dt)
    states = propagate_linear(hold, force, np.zeros(plant.n_states))
    return motion_outputs(plant, states, np.zeros_like(force), force, x_bow)


def _linearisation_error(ds: xr.Dataset, jacobian: np.ndarray, rest) -> tuple[float, float]:
    """RMS gap between the full-lift and the linearised-lift force and moment of the achieved angles, relative."""
    angles = np.stack([ds[n].values for n in ("fin_angle", "flap_angle", "tab_angle")], axis=1)
    linear = (angles - np.asarray(rest)) @ jacobian.T
    full = np.stack([ds["achieved_force"].values, ds["achieved_moment"].values], axis=1)
    gap = np.sqrt(np.mean((full - linear) ** 2, axis=0)) / np.maximum(np.sqrt(np.mean(full**2, axis=0)), 1e-30)
    return float(gap[0]), float(gap[1])


def _annotate(ds: xr.Dataset, solution: LimitSolution, goal: MotionObjective, replayed: float,
              errors: tuple[float, float], start_time: float) -> xr.Dataset:
    """The limit's figures as attributes of the replayed dataset; the planned angles as variables."""
    ds = ds.copy()
    n = ds.sizes["time"]
    for i, name in enumerate(("fin", "flap", "tab")):
        ds[f"planned_{name}_angle"] = ("time", solution.achieved_angles[:n, i],
                                       {"units": "rad", "long_name": f"achieved {name} angle the limit's QP predicts"})
    ds.attrs.update({
        "controller": f"limit-{goal.name}", "limit_objective": goal.name,
        "limit_objective_value": solution.objective, "limit_replayed_objective": replayed,
        "limit_solver": solution.solver, "limit_solve_seconds": solution.seconds, "limit_solve_cpu_seconds": solution.cpu_seconds,
        "limit_iterations": solution.iterations, "limit_start_time": float(start_time),
        "lift_linearisation_error_force": errors[0], "lift_linearisation_error_moment": errors[1],
    })
    return ds
