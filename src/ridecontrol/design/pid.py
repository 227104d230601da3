"""PD and PID baseline ride controllers (the paper compares its μ controller with PD).

Structure: two decoupled channels, heave → F_u and pitch → M_u,

    F_u = −(k_p,3 ξ3 + k_i,3 ∫ξ3 + k_d,3 s/(τ s + 1) ξ3)
    M_u = −(k_p,5 ξ5 + k_i,5 ∫ξ5 + k_d,5 s/(τ s + 1) ξ5)

(PD: ``k_i = 0`` and no integrator state). The minus sign is inside the
controller so that ``u = K y`` as for every :class:`ridecontrol.controller.LinearController`:
an upward heave is opposed by a downward force, a bow-down pitch by a bow-up
moment. The derivative is filtered by a first-order lag of time constant τ so
that the controller is proper (finite gain ``k_d/τ`` at high frequency).

Realisation per channel, states ``[x_i, x_f]``: ``ẋ_i = y``, ``ẋ_f = (y − x_f)/τ``,
``u = −(k_p y + k_i x_i + (k_d/τ)(y − x_f))`` since ``s/(τs+1) = (1/τ)(1 − 1/(τs+1))``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import control
import numpy as np

from ..controller import LinearController
from ..errors import InputError
from ..model.dofs import CONTROL_INPUTS, MOTIONS

__all__ = ["pid_controller", "pid_statespace"]


def pid_statespace(kp: Sequence[float], ki: Sequence[float] | None, kd: Sequence[float],
                   tau: Sequence[float] | float) -> control.StateSpace:
    """State-space realisation of the decoupled PD/PID law (module docstring).

    Parameters
    ----------
    kp : (float, float)
        Proportional gains [N/m, N m/rad], ≥ 0.
    ki : (float, float) or None
        Integral gains [N/(m s), N m/(rad s)], ≥ 0; ``None`` for PD (no integrator states).
    kd : (float, float)
        Derivative gains [N s/m, N m s/rad], ≥ 0.
    tau : float or (float, float)
        Derivative filter time constants [s], > 0.

    Returns
    -------
    control.StateSpace
        From [heave, pitch] to [F_u, M_u]; 2 states (PD) or 4 (PID).
    """
    kp_, kd_ = _gains("kp", kp), _gains("kd", kd)
    tau_ = np.broadcast_to(np.asarray(tau, dtype=float), (2,)).copy()
    if np.any(~np.isfinite(tau_)) or np.any(tau_ <= 0):
        raise InputError("tau", f"derivative filter time constants must be > 0 s, got {tau_.tolist()}")
    with_integral = ki is not None
    ki_ = _gains("ki", ki) if with_integral else np.zeros(2)
    blocks = []
    for ch in range(2):
        t = tau_[ch]
        if with_integral:
            a = np.array([[0.0, 0.0], [0.0, -1.0 / t]])
            b = np.array([[1.0], [1.0 / t]])
            c = -np.array([[ki_[ch], -kd_[ch] / t]])
        else:
            a = np.array([[-1.0 / t]])
            b = np.array([[1.0 / t]])
            c = -np.array([[-kd_[ch] / t]])
        d = -np.array([[kp_[ch] + kd_[ch] / t]])
        blocks.append(control.ss(a, b, c, d))
    sys = control.append(*blocks)
    return control.ss(sys.A, sys.B, sys.C, sys.D, inputs=list(MOTIONS), outputs=list(CONTROL_INPUTS))


def pid_controller(kp: Sequence[float], kd: Sequence[float], tau: Sequence[float] | float,
                   ki: Sequence[float] | None = None, *, name: str = "pd",
                   metadata: Mapping[str, Any] | None = None) -> LinearController:
    """PD (``ki=None``) or PID baseline as a :class:`LinearController`.

    Parameters
    ----------
    kp, kd, tau, ki
        As :func:`pid_statespace`.
    name : str
        Controller name.
    metadata : mapping, optional
        Extra metadata (tuning objective etc.); the gains are always recorded.

    Returns
    -------
    LinearController
        ``kind`` is ``"pid"`` if ``ki`` is given, else ``"pd"``.
    """
    sys = pid_statespace(kp, ki, kd, tau)
    meta = {"structure": "decoupled: heave -> F_u, pitch -> M_u; u = -(kp y + ki int y + kd s/(tau s+1) y)",
            "kp": _gains("kp", kp).tolist(), "kd": _gains("kd", kd).tolist(),
            "ki": None if ki is None else _gains("ki", ki).tolist(),
            "tau_s": np.broadcast_to(np.asarray(tau, dtype=float), (2,)).tolist(), **dict(metadata or {})}
    return LinearController(sys, name=name, kind="pd" if ki is None else "pid", metadata=meta)


def _gains(field: str, values: Sequence[float]) -> np.ndarray:
    """Two finite non-negative gains or InputError."""
    g = np.asarray(values, dtype=float).reshape(-1)
    if g.shape != (2,) or np.any(~np.isfinite(g)) or np.any(g < 0):
        raise InputError(field, f"expected two finite gains >= 0 (heave, pitch), got {np.asarray(values).tolist()}")
    return g
