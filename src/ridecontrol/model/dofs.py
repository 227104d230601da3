"""Names of the degrees of freedom and signals, written once for the whole package.

The hydrodynamic data use Capytaine's DOF labels (``"Heave"``, ``"Pitch"``); the
state-space models and controllers use lower-case signal names. Axes and signs are
those of ``docs/conventions.md``.
"""

from __future__ import annotations

__all__ = ["CONTROL_INPUTS", "DOFS", "MOTIONS", "STATE_NAMES", "WAVE_INPUTS"]

#: Capytaine's labels of the two rigid-body modes the package models.
DOFS: tuple[str, str] = ("Heave", "Pitch")
#: Measured motions, the controllers' inputs [m, rad].
MOTIONS: tuple[str, str] = ("heave", "pitch")
#: State of the constant-coefficient model, ``x = [ξ3', ξ5', ξ3, ξ5]``.
STATE_NAMES: tuple[str, ...] = ("heave_velocity", "pitch_velocity", "heave", "pitch")
#: Wave force and moment on the hull [N, N·m].
WAVE_INPUTS: tuple[str, str] = ("F3", "F5")
#: Control force and moment demanded of the actuators [N, N·m].
CONTROL_INPUTS: tuple[str, str] = ("F_u", "M_u")
