"""Servo model: first-order lag with rate and angle saturation (SPEC §5).

Per step Δt the achieved angle moves towards the demanded one as an exact
first-order lag, ``Δ = (α_d − α)(1 − e^{−Δt/T})``, then the move is limited to
``|Δ| ≤ rate·Δt`` and the angle to its limits. The simulator computes forces from
the **achieved** angles.

Default time constant T = 0.15 s at full scale (typical of hydraulic fin servos,
0.1–0.2 s); Froude-scaled by 1/√λ for model scale.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .actuator_set import ActuatorLimits, ActuatorSet

__all__ = ["DEFAULT_TIME_CONSTANT", "Servo", "scalar_servo_step", "servo_step"]

DEFAULT_TIME_CONSTANT: float = 0.15
"""Servo first-order time constant at full scale [s]."""


def servo_step(current: np.ndarray, demanded: np.ndarray, dt: float, time_constant: float,
               limits: ActuatorLimits) -> np.ndarray:
    """One servo step for angles of shape (..., 3) (pure function).

    Parameters
    ----------
    current, demanded : array_like, shape (..., 3)
        Achieved angles now and demanded angles (fin, flap, tab) [rad].
    dt : float
        Step [s], > 0.
    time_constant : float
        First-order time constant T [s], ≥ 0 (0 = no lag).
    limits : ActuatorLimits
        Angle and rate limits.

    Returns
    -------
    ndarray, shape (..., 3)
        Achieved angles after the step.
    """
    if not (dt > 0.0 and math.isfinite(dt)):
        raise InputError("dt", f"must be a finite number of seconds > 0, got {dt!r}")
    cur = np.asarray(current, dtype=float)
    dem = np.asarray(demanded, dtype=float)
    if not np.all(np.isfinite(dem)):
        raise InputError("demanded", "servo demand must be finite")
    gain = 1.0 if time_constant == 0.0 else -math.expm1(-dt / time_constant)
    step = np.asarray(limits.rate) * dt
    move = np.clip((dem - cur) * gain, -step, step)
    return np.clip(cur + move, limits.lower, limits.upper)


def scalar_servo_step(limits: ActuatorLimits, time_constant: float, dt: float):
    """The law of :func:`servo_step` as a pure-Python function of 3-tuples at a fixed step.

    A simulator calls the servo at every integration step; without numpy
    overhead one step of three angles is ~20× faster.

    Parameters
    ----------
    limits : ActuatorLimits
        Angle and rate limits.
    time_constant : float
        First-order time constant T [s], ≥ 0.
    dt : float
        Step [s], > 0.

    Returns
    -------
    callable
        ``step(current, demanded) -> achieved`` on (fin, flap, tab) tuples [rad].
    """
    if not (dt > 0.0 and math.isfinite(dt)):
        raise InputError("dt", f"must be a finite number of seconds > 0, got {dt!r}")
    gain = 1.0 if time_constant == 0.0 else -math.expm1(-dt / time_constant)
    bounds = [(float(lo), float(hi), float(r) * dt) for lo, hi, r in zip(limits.lower, limits.upper, limits.rate)]

    def step(current, demanded):
        out = []
        for (lo, hi, max_move), a, d in zip(bounds, current, demanded):
            move = (d - a) * gain
            move = max_move if move > max_move else (-max_move if move < -max_move else move)
            a = a + move
            out.append(lo if a < lo else (hi if a > hi else a))
        return tuple(out)

    return step


class Servo:
    """Stateful servo of the three surfaces (fin, flap, tab), vectorisable over leading axes.

    Parameters
    ----------
    limits : ActuatorLimits
        Angle and rate limits.
    time_constant : float
        First-order time constant T [s].
    initial : array_like, shape (..., 3), optional
        Initial achieved angles (default zeros), clipped to the limits.
    """

    def __init__(self, limits: ActuatorLimits, time_constant: float = DEFAULT_TIME_CONSTANT,
                 initial=None) -> None:
        if not (math.isfinite(time_constant) and time_constant >= 0.0):
            raise InputError("time_constant", f"must be a finite number of seconds >= 0, got {time_constant!r}")
        self.limits = limits
        self.time_constant = float(time_constant)
        self.angles = np.zeros(3)
        self.reset(np.zeros(3) if initial is None else initial)

    @classmethod
    def for_actuators(cls, actuators: ActuatorSet, time_constant: float | None = None, initial=None) -> "Servo":
        """Servo of an actuator set; default T = 0.15 s Froude-scaled to the set's scale."""
        t = DEFAULT_TIME_CONSTANT / math.sqrt(actuators.scale) if time_constant is None else time_constant
        return cls(actuators.limits, t, initial)

    def reset(self, angles) -> None:
        """Set the achieved angles (clipped to the limits).

        Parameters
        ----------
        angles : array_like, shape (..., 3)
            Fin, flap and tab angles [rad].
        """
        a = np.asarray(angles, dtype=float)
        if a.shape[-1:] != (3,) or not np.all(np.isfinite(a)):
            raise InputError("angles", "expected finite (fin, flap, tab) angles in the last axis")
        self.angles = np.clip(a, self.limits.lower, self.limits.upper)

    def step(self, demanded, dt: float) -> np.ndarray:
        """Advance one step towards ``demanded`` and return the achieved angles (a copy).

        Parameters
        ----------
        demanded : array_like, shape (..., 3)
            Demanded fin, flap and tab angles [rad].
        dt : float
            Step length [s].

        Returns
        -------
        ndarray
            The achieved angles [rad].
        """
        self.angles = servo_step(self.angles, demanded, dt, self.time_constant, self.limits)
        return self.angles.copy()
