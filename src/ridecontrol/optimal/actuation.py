"""The control-driven vessel at the control step: plant + servos + linearised lift, exactly as the simulator steps it.

The closed-loop simulator (:mod:`ridecontrol.simulation.closedloop`) holds the
commanded angles ``c`` over a control step of ``m`` integration steps; at each
integration step the servo moves the achieved angles ``δ`` by
``g (c − δ)`` with ``g = 1 − e^{−dt/T}`` (clipped to the rate limit), and the plant's
control-driven state advances by the zero-order hold of the lift force of ``δ``.
With the lift linearised about the rest angles, ``f ≈ G (δ − δ_rest)``, and the
servo kept out of rate saturation (``|c − δ| g ≤ rate·dt`` at the start of each
control step, where the move is largest), this is linear:

    s[j+1] = Ā s[j] + B̄ c̃,   s = [x; δ̃],   δ̃ = δ − δ_rest,  c̃ = c − δ_rest.

:class:`ActuationModel` composes ``m`` of these into the control-step map
``s[K+1] = F s[K] + E c̃[K]`` and gives every integration step's outputs
(heave, pitch, heave/pitch acceleration, bow acceleration) as
``y[K, j] = M_j s[K] + N_j c̃[K]``. It works on any
:class:`~ridecontrol.vessel.plant.LinearPlant` (any number of states whose
first four are ``[ξ3', ξ5', ξ3, ξ5]``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..actuators.actuator_set import ActuatorSet
from ..errors import InputError
from ..model.dofs import MOTIONS
from ..simulation.discretisation import zero_order_hold
from ..vessel.plant import LinearPlant

__all__ = ["OUTPUTS", "ActuationModel", "actuation_model", "lift_jacobian", "simulate_model"]

OUTPUTS: tuple[str, ...] = (*MOTIONS, *(f"{m}_acceleration" for m in MOTIONS), "bow_acceleration")
"""Motion outputs the model predicts, in this order."""


def lift_jacobian(actuators: ActuatorSet, rest: tuple[float, float, float], samples: int = 61) -> np.ndarray:
    """Linearised lift ``∂(F, M)/∂(fin, flap, tab)`` about the rest angles, fitted over each angle's travel.

    Each column is the least-squares slope, through the rest point, of the full
    lift model's force and moment as one angle sweeps its whole range with the
    others at rest. Over the travel the optimiser uses this is closer than the
    tangent at rest: the T-foil's lift curve steepens by ~5 % towards ±15° fin.

    Parameters
    ----------
    actuators : ActuatorSet
        Actuators at the speed.
    rest : tuple of 3 float
        Operating point [rad].
    samples : int
        Angles per sweep.

    Returns
    -------
    ndarray, shape (2, 3)
        Force [N/rad] and moment [N m/rad] per radian of each angle.
    """
    base = np.array(actuators.force_moment_of(*rest))
    jac = np.zeros((2, 3))
    for i in range(3):
        sweep = np.linspace(actuators.limits.lower[i], actuators.limits.upper[i], samples)
        angles = np.tile(np.asarray(rest, dtype=float), (samples, 1))
        angles[:, i] = sweep
        d = sweep - rest[i]
        rise = np.asarray(actuators.force_moment(angles)) - base
        jac[:, i] = d @ rise / (d @ d)
    return jac


@dataclass(frozen=True)
class ActuationModel:
    """Control-step model of the control-driven vessel (see the module docstring).

    Parameters
    ----------
    f, e : ndarray
        ``s[K+1] = F s[K] + E c̃[K]`` (shapes (ns, ns), (ns, 3)).
    m_out, n_out : ndarray
        ``y[K, j] = M_j s[K] + N_j c̃[K]`` for the integration steps j of a control
        step (shapes (m, ny, ns), (m, ny, 3)); outputs :data:`OUTPUTS`.
    n_plant : int
        Plant states (``s = [x (n_plant); δ̃ (3)]``).
    steps : int
        Integration steps per control step.
    dt : float
        Integration step [s].
    rest : ndarray, shape (3,)
        Rest angles [rad].
    lower, upper : ndarray, shape (3,)
        Angle limits relative to the rest angles [rad].
    command_gap : ndarray, shape (3,)
        Largest ``|c − δ|`` that keeps the servo out of rate saturation [rad].
    jacobian : ndarray, shape (2, 3)
        Linearised lift ``G``.
    servo_gain : float
        ``g = 1 − e^{−dt/T}``: the fraction of ``c − δ`` the servo moves per integration step.
    """

    f: np.ndarray
    e: np.ndarray
    m_out: np.ndarray
    n_out: np.ndarray
    n_plant: int
    steps: int
    dt: float
    rest: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    command_gap: np.ndarray
    jacobian: np.ndarray
    servo_gain: float

    @property
    def n_states(self) -> int:
        """States of the control-step model (plant + three angles)."""
        return int(self.f.shape[0])

    @property
    def control_dt(self) -> float:
        """Control step [s]."""
        return self.steps * self.dt


def actuation_model(plant: LinearPlant, actuators: ActuatorSet, *, dt: float, steps: int, time_constant: float,
                    rest: tuple[float, float, float], x_bow: float) -> ActuationModel:
    """Build the control-step model of plant + servos + linearised lift.

    Parameters
    ----------
    plant : LinearPlant
        Vessel dynamics (any order; states 0..3 = ``[ξ3', ξ5', ξ3, ξ5]``).
    actuators : ActuatorSet
        Lift model and limits at the speed.
    dt : float
        Integration step [s].
    steps : int
        Integration steps per control step (≥ 1).
    time_constant : float
        Servo time constant T [s] (> 0).
    rest : tuple of 3 float
        Rest angles about which the lift is linearised [rad].
    x_bow : float
        Longitudinal position of the bow [m] (bow acceleration ``ξ3'' − x ξ5''``).

    Returns
    -------
    ActuationModel
        The model.
    """
    if steps < 1:
        raise InputError("steps", f"must be >= 1 integration step per control step, got {steps}")
    if not time_constant > 0.0:
        raise InputError("time_constant", f"the servo lag must be > 0 s for this model, got {time_constant!r}")
    n = plant.n_states
    jac = lift_jacobian(actuators, rest)
    phi, gamma = zero_order_hold(plant.a, plant.b_control, dt)
    g = -math.expm1(-dt / time_constant)
    a_step = np.zeros((n + 3, n + 3))
    a_step[:n, :n] = phi
    a_step[:n, n:] = gamma @ jac
    a_step[n:, n:] = (1.0 - g) * np.eye(3)
    b_step = np.zeros((n + 3, 3))
    b_step[n:] = g * np.eye(3)
    out = _output_map(plant, jac, x_bow)
    m_out, n_out, f, e = _compose(a_step, b_step, out, steps)
    rest_arr = np.asarray(rest, dtype=float)
    gap = np.asarray(actuators.limits.rate) * dt / g
    return ActuationModel(f=f, e=e, m_out=m_out, n_out=n_out, n_plant=n, steps=steps, dt=dt, rest=rest_arr,
                          lower=np.asarray(actuators.limits.lower) - rest_arr,
                          upper=np.asarray(actuators.limits.upper) - rest_arr, command_gap=gap, jacobian=jac,
                          servo_gain=g)


def _output_map(plant: LinearPlant, jac: np.ndarray, x_bow: float) -> np.ndarray:
    """Rows of :data:`OUTPUTS` as functions of ``s = [x; δ̃]`` at one integration step."""
    n = plant.n_states
    acc = np.hstack([plant.a[:2], plant.b_control[:2] @ jac])  # [ξ3'', ξ5''] = A x + B_u G δ̃
    out = np.zeros((len(OUTPUTS), n + 3))
    out[0, 2] = 1.0
    out[1, 3] = 1.0
    out[2:4] = acc
    out[4] = acc[0] - x_bow * acc[1]
    return out


def _compose(a_step: np.ndarray, b_step: np.ndarray, out: np.ndarray, steps: int):
    """Outputs of each integration step and the control-step transition, from the one-step map."""
    ns = a_step.shape[0]
    power = np.eye(ns)
    forced = np.zeros((ns, 3))
    m_out, n_out = [], []
    for _ in range(steps):
        m_out.append(out @ power)
        n_out.append(out @ forced)
        power = a_step @ power
        forced = a_step @ forced + b_step
    return np.array(m_out), np.array(n_out), power, forced


def simulate_model(model: ActuationModel, commands: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Run the linear control-step model from rest (reference for tests and replay checks).

    Parameters
    ----------
    model : ActuationModel
        The model.
    commands : ndarray, shape (N, 3)
        Commanded angles relative to rest ``c̃[K]`` [rad].

    Returns
    -------
    states : ndarray, shape (N, ns)
        ``s[K]`` at the start of each control step.
    outputs : ndarray, shape (N·m, len(OUTPUTS))
        Outputs at every integration step.
    """
    s = np.zeros(model.n_states)
    states, outputs = [], []
    for c in commands:
        states.append(s)
        outputs.append(np.einsum("jos,s->jo", model.m_out, s) + np.einsum("joc,c->jo", model.n_out, c))
        s = model.f @ s + model.e @ c
    return np.array(states), np.concatenate(outputs, axis=0)
