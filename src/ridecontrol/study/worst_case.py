"""Worst-case coefficients of the box from μ analysis of the robust-stability loop.

The loop seen by the eight real δ is M(jω) = F_l(P, K) from w to z, with P the
LFT of the perturbed heave/pitch model (:mod:`ridecontrol.uncertainty.lft`) and K
the controller. At the frequency of the largest achieved lower bound, the
perturbation Δ* that :func:`ridecontrol.robust.mu.mussv` returns makes
det(I − M Δ*) = 0 with σ̄(Δ*) = 1/μ; it is the most destabilising direction.
Scaled to the box boundary (max |δ_i| = 1) it is the worst case flown by the
robustness study.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..controller import load_controller
from ..design.plant import DELTA_INPUTS
from ..model.dofs import CONTROL_INPUTS
from ..robust.freqresp import freqresp
from ..robust.interconnect import closed_loop
from ..robust.mu import mussv
from ..uncertainty.lft import N_DELTA, parameter_box, uncertain_plant
from ..vessel.vessel import Vessel
from .controllers import DesignPoint, design_point_case

__all__ = ["robust_stability_loop", "worst_case_delta"]


def robust_stability_loop(vessel: Vessel, point: DesignPoint, controller_file: str | Path):
    """State space of the Δ-channel loop w → z closed with the controller.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    point : DesignPoint
        Speed, sea state (for the design frequency) and box size.
    controller_file : path-like
        Controller NetCDF.

    Returns
    -------
    control.StateSpace
        Eight inputs w, eight outputs z.
    """
    nominal = design_point_case(vessel, point).coefficients  # the model the controller was designed on
    plant = uncertain_plant(parameter_box(nominal, point.uncertainty)).statespace()
    p = plant[:, list(DELTA_INPUTS + CONTROL_INPUTS)]  # w and u: the wave force is dropped
    k = load_controller(controller_file).system
    return closed_loop(p, k, 2, 2)


def worst_case_delta(vessel: Vessel, point: DesignPoint, controller_file: str | Path,
                     omega: np.ndarray | None = None) -> tuple[np.ndarray, float, float]:
    """The μ-analysis worst-case perturbation on the box boundary.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    point : DesignPoint
        Design point (speed, sea, box size).
    controller_file : path-like
        Controller NetCDF.
    omega : ndarray, optional
        Frequency grid [rad/s]; default 100 points log-spaced over 0.1–30 rad/s.

    Returns
    -------
    delta : ndarray, shape (8,)
        Worst-case δ with max |δ_i| = 1 (order A33, A35, A53, A55, B33, B35, B53, B55).
    mu_lower : float
        Peak achieved robust-stability μ lower bound.
    omega_peak : float
        Frequency of that peak [rad/s].
    """
    grid = np.logspace(-1, np.log10(30.0), 100) if omega is None else np.asarray(omega, dtype=float)
    m = freqresp(robust_stability_loop(vessel, point, controller_file), grid)
    result = mussv(m, [[-1, 0]] * N_DELTA)
    i = int(np.argmax(result.lower))
    d = np.real(np.diag(result.delta[i]))
    if not np.any(d):
        return np.zeros(N_DELTA), 0.0, float(grid[i])
    return d / np.max(np.abs(d)), float(result.lower[i]), float(grid[i])
