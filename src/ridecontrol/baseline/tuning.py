"""Tuning of the PD/PID baselines on the same weighted objective as the μ design.

The objective is the nominal-performance figure of the μ design: the peak over
frequency of ``σ̄(N(jω))``, where ``N`` is the closed loop of the *nominal*
generalised plant (Δ = 0) from the normalised wave-induced motion and sensor
noise ``[d̂, n̂]`` to the weighted outputs ``[W_p (heave, pitch), W_r (F_u, M_u)]``
(:mod:`ridecontrol.robust.design`). It is minimised over the gains with SciPy's
Nelder–Mead simplex on ``log10`` of the gains normalised by the vessel's own
coefficients (``k_p`` by ``C_kk``, ``k_d`` by ``B_kk``, ``k_i`` by ``C_kk ω_e``), from
several seeded starting points; a gain set whose closed loop is not stable gets a
penalty larger than any stable value, so the optimum is stabilising. The
derivative filter time constant is fixed, ``τ = 1/(N_f ω_e)`` (default ``N_f = 5``
at the design encounter frequency ω_e): it is what makes the law proper, not a
tuning knob.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from ..controller import LinearController
from ..errors import InputError
from .pid import pid_controller, pid_statespace

__all__ = ["BaselineTuning", "nominal_objective", "tune_baseline", "tune_baseline_rms"]


@dataclass(frozen=True)
class BaselineTuning:
    """Result of :func:`tune_baseline`.

    Attributes
    ----------
    controller : LinearController
        The tuned PD or PID controller (physical units, ``u = K y``).
    objective : float
        Peak σ̄ of the weighted nominal closed loop (the NP figure of the μ design).
    evaluations : int
        Number of objective evaluations.
    """

    controller: LinearController
    objective: float
    evaluations: int


def _nominal_blocks(gp, omega: np.ndarray):
    """Frequency responses of the nominal plant blocks (Δ channels removed), scaled units."""
    from ..robust.lft import freqresp
    from ..uncertainty.lft import N_DELTA

    p = freqresp(gp.P, omega)[:, N_DELTA:, N_DELTA:]
    return p[:, :4, :4], p[:, :4, 4:], p[:, 4:, :4], p[:, 4:, 4:]


def _controller_response(kp, ki, kd, tau, omega: np.ndarray, u_scale, y_scale) -> np.ndarray:
    """Scaled diagonal PID response ``U⁻¹ K(jω) Y`` (shape (n, 2, 2))."""
    s = 1j * omega[:, None]
    k = -(kp[None, :] + kd[None, :] * s / (tau[None, :] * s + 1.0))
    if ki is not None:
        k = k - ki[None, :] / s
    k = k * (y_scale / u_scale)[None, :]
    out = np.zeros((omega.size, 2, 2), dtype=complex)
    out[:, 0, 0], out[:, 1, 1] = k[:, 0], k[:, 1]
    return out


def nominal_objective(gp, controller: LinearController, omega: np.ndarray) -> float:
    """Peak σ̄ over ``omega`` of the weighted nominal closed loop ``[d̂, n̂] → [e_p, e_u]``.

    Parameters
    ----------
    gp : ridecontrol.robust.design.GeneralisedPlant
        The generalised plant of the design.
    controller : LinearController
        Any controller in physical units.
    omega : ndarray
        Frequencies [rad/s].

    Returns
    -------
    float
        ``max_ω σ̄(N(jω))`` (``inf`` if the nominal loop is unstable).
    """
    from ..robust.design import closed_loop_matrix
    from ..model.statespace import state_space_matrices

    a, _, b = state_space_matrices(gp.box.nominal)
    c = np.hstack([np.zeros((2, 2)), np.eye(2)])
    if np.linalg.eigvals(closed_loop_matrix(a, b, c, controller.system)).real.max() >= 0:
        return math.inf
    p11, p12, p21, p22 = _nominal_blocks(gp, omega)
    # Scaled controller U⁻¹ K Y of the scaled plant.
    k = controller.frequency_response(omega) * gp.y_scale[None, None, :] / gp.u_scale[None, :, None]
    return _peak(p11, p12, p21, p22, k)


def _instability_penalty(a: np.ndarray, b: np.ndarray, c: np.ndarray, sys) -> float:
    """0 if the loop ``u = K y`` on ``(a, b, c)`` is stable (margin 1e-6), else a penalty above any stable objective."""
    from ..robust.design import closed_loop_matrix

    abscissa = np.linalg.eigvals(closed_loop_matrix(a, b, c, sys)).real.max()
    return 0.0 if abscissa < -1e-6 else 1e6 * (1.0 + abscissa)


def _best_of_starts(objective, starts, max_evaluations: int, fatol: float):
    """Nelder–Mead from each start; the best result."""
    best = None
    for x0 in starts:
        res = minimize(objective, x0, method="Nelder-Mead",
                       options={"maxfev": max_evaluations, "xatol": 1e-3, "fatol": fatol})
        if best is None or res.fun < best.fun:
            best = res
    return best


def _peak(p11, p12, p21, p22, k) -> float:
    """max_ω σ̄(P11 + P12 K (I − P22 K)⁻¹ P21)."""
    eye = np.eye(2)[None]
    n = p11 + p12 @ k @ np.linalg.solve(eye - p22 @ k, p21)
    return float(np.linalg.svd(n, compute_uv=False)[:, 0].max())


def tune_baseline(gp, kind: str = "pd", *, filter_ratio: float = 5.0, omega: np.ndarray | None = None,
                  n_starts: int = 4, seed: int = 0, max_evaluations: int = 600,
                  name: str | None = None) -> BaselineTuning:
    """Tune a PD or PID baseline by minimising the weighted nominal H∞ objective.

    Parameters
    ----------
    gp : ridecontrol.robust.design.GeneralisedPlant
        Generalised plant of the μ design (same weights, nominal model used).
    kind : {"pd", "pid"}
        Controller structure.
    filter_ratio : float
        ``N_f``: derivative filter ``τ = 1/(N_f ω_e)``.
    omega : ndarray, optional
        Frequency grid [rad/s] (default 120 log points over 0.01–100 rad/s plus the dense resonance band of
        :func:`ridecontrol.robust.design.design_frequency_grid`).
    n_starts : int
        Number of Nelder–Mead starts for PD (the first from unit normalised gains, the others
        seeded random); PID starts from the tuned PD with small integral gains.
    seed : int
        Seed of the random starting points.
    max_evaluations : int
        Objective evaluations per start.
    name : str, optional
        Controller name.

    Returns
    -------
    BaselineTuning
        The best controller found and its objective.
    """
    from ..model.statespace import state_space_matrices

    if kind not in ("pd", "pid"):
        raise InputError("kind", f"baseline must be 'pd' or 'pid', got {kind!r}")
    if filter_ratio <= 0 or not math.isfinite(filter_ratio):
        raise InputError("filter_ratio", f"must be > 0, got {filter_ratio!r}")
    nominal = gp.box.nominal
    w_e = float(nominal.encounter_omega)
    tau = np.full(2, 1.0 / (filter_ratio * w_e))
    if omega is None:
        from ..robust.design import design_frequency_grid
        from ..robust.weights import DisturbanceBand

        centre = np.asarray(gp.weights.parameters["disturbance_centre_rad_s"], dtype=float)
        band = DisturbanceBand(centre=centre, damping=gp.weights.parameters["disturbance_damping"],
                               amplitude=gp.weights.parameters["disturbance_amplitude"])
        grid = np.unique(np.concatenate([np.logspace(-2, 2, 120), design_frequency_grid(nominal, band)]))
    else:
        grid = np.asarray(omega, dtype=float)
    p11, p12, p21, p22 = _nominal_blocks(gp, grid)
    a, _, b = state_space_matrices(nominal)
    c = np.hstack([np.zeros((2, 2)), np.eye(2)])
    scale_p = np.diag(nominal.stiffness).copy()
    scale_d = np.diag(nominal.damping).copy()
    scale_i = scale_p * w_e
    evaluations = 0

    def gains(theta: np.ndarray):
        g = 10.0 ** np.clip(theta, -8, 4)
        kp, kd = g[0:2] * scale_p, g[2:4] * scale_d
        ki = g[4:6] * scale_i if kind == "pid" else None
        return kp, ki, kd

    def objective(theta: np.ndarray) -> float:
        nonlocal evaluations
        evaluations += 1
        kp, ki, kd = gains(theta)
        penalty = _instability_penalty(a, b, c, pid_statespace(kp, ki, kd, tau))
        if penalty:
            return penalty
        k = _controller_response(kp, ki, kd, tau, grid, gp.u_scale, gp.y_scale)
        return _peak(p11, p12, p21, p22, k)

    rng = np.random.default_rng(seed)
    starts = [np.zeros(4)] + [rng.uniform(-2.0, 1.0, 4) for _ in range(max(0, n_starts - 1))]
    if kind == "pid":
        # PID contains PD as k_i → 0: start from (PD optimum, small k_i) so PID is never worse.
        pd = tune_baseline(gp, "pd", filter_ratio=filter_ratio, omega=grid, n_starts=n_starts, seed=seed,
                           max_evaluations=max_evaluations)
        pd_theta = np.log10(np.concatenate([pd.controller.metadata["kp"] / scale_p,
                                            pd.controller.metadata["kd"] / scale_d]).clip(1e-8))
        starts = [np.concatenate([pd_theta, [-8.0, -8.0]]), np.concatenate([pd_theta, [-3.0, -3.0]]),
                  np.concatenate([pd_theta, [-1.5, -1.5]])]
        evaluations += pd.evaluations
    best = _best_of_starts(objective, starts, max_evaluations, 1e-5)
    # Polish the best start (Nelder–Mead restarts escape a collapsed simplex).
    res = minimize(objective, best.x, method="Nelder-Mead",
                   options={"maxfev": max_evaluations, "xatol": 1e-4, "fatol": 1e-6})
    if res.fun <= best.fun:
        best = res
    kp, ki, kd = gains(best.x)
    label = name or f"{kind}-baseline"
    meta = {"tuning": "min peak sigma_max of weighted nominal closed loop [d,n] -> [Wp y, Wr u] "
                      "(Nelder-Mead on log gains)",
            "objective_peak": float(best.fun), "filter_ratio": float(filter_ratio),
            "evaluations": int(evaluations), "seed": int(seed), "n_starts": int(n_starts),
            "design_encounter_omega_rad_s": w_e}
    controller = pid_controller(kp, kd, tau, ki, name=label, metadata=meta)
    return BaselineTuning(controller=controller, objective=float(best.fun), evaluations=evaluations)


def tune_baseline_rms(case, demand_budget: np.ndarray, *, filter_ratio: float = 5.0, n_starts: int = 6,
                      seed: int = 0, max_evaluations: int = 800, name: str | None = None) -> BaselineTuning:
    """Tune a PD for the least RMS motion in the design sea with a given RMS actuator budget.

    This is the "fair" baseline of the comparison studies: it minimises
    ``(σ_heave/σ_heave,0)² + (σ_pitch/σ_pitch,0)²`` of the linear closed loop in the
    design sea (:func:`ridecontrol.robust.design.closed_loop_rms`, the wave-induced
    motion spectrum of the case), subject to the RMS demand of each channel
    ``[F_u, M_u]`` staying within ``demand_budget`` — e.g. the RMS demand of the μ
    controller, so that both use the same actuator effort — and to closed-loop
    stability. Gains are searched as in :func:`tune_baseline` (log gains normalised
    by the vessel's coefficients, seeded Nelder–Mead starts, penalties).

    Parameters
    ----------
    case : ridecontrol.robust.design.DesignCase
        Design case with ``encounter_grid`` and ``motion_density``.
    demand_budget : array_like, shape (2,)
        Largest allowed RMS F_u [N] and M_u [N m].
    filter_ratio : float
        ``N_f``: derivative filter ``τ = 1/(N_f ω_e)``.
    n_starts : int
        Number of Nelder–Mead starts (the first from unit normalised gains).
    seed : int
        Seed of the other starting points.
    max_evaluations : int
        Objective evaluations per start.
    name : str, optional
        Controller name.

    Returns
    -------
    BaselineTuning
        The controller and its objective (the normalised mean-square motion).
    """
    from ..robust.design import closed_loop_rms
    from ..model.statespace import state_space_matrices

    if case.encounter_grid is None or case.motion_density is None:
        raise InputError("case", "needs encounter_grid and motion_density (ridecontrol.robust.design.design_case)")
    budget = np.asarray(demand_budget, dtype=float)
    if budget.shape != (2,) or np.any(~np.isfinite(budget)) or np.any(budget <= 0):
        raise InputError("demand_budget", f"expected two RMS demands > 0 (F_u N, M_u N m), got {budget.tolist()}")
    nominal = case.coefficients
    w_e = float(nominal.encounter_omega)
    tau = np.full(2, 1.0 / (filter_ratio * w_e))
    a, _, b = state_space_matrices(nominal)
    c = np.hstack([np.zeros((2, 2)), np.eye(2)])
    scale_p, scale_d = np.diag(nominal.stiffness).copy(), np.diag(nominal.damping).copy()
    evaluations = 0

    def gains(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        g = 10.0 ** np.clip(theta, -8, 4)
        return g[0:2] * scale_p, g[2:4] * scale_d

    def objective(theta: np.ndarray) -> float:
        nonlocal evaluations
        evaluations += 1
        kp, kd = gains(theta)
        sys = pid_statespace(kp, None, kd, tau)
        penalty = _instability_penalty(a, b, c, sys)
        if penalty:
            return penalty
        rms = closed_loop_rms(nominal, sys, case.encounter_grid, case.motion_density)
        excess = np.maximum(rms["demand"] / budget - 1.0, 0.0)
        return float(np.sum(rms["ratio"] ** 2) + 1e3 * np.sum(excess**2))

    rng = np.random.default_rng(seed)
    starts = [np.zeros(4)] + [rng.uniform(-2.0, 1.0, 4) for _ in range(max(0, n_starts - 1))]
    best = _best_of_starts(objective, starts, max_evaluations, 1e-6)
    kp, kd = gains(best.x)
    rms = closed_loop_rms(nominal, pid_statespace(kp, None, kd, tau), case.encounter_grid, case.motion_density)
    meta = {"tuning": "min (sigma_heave/sigma_0)^2 + (sigma_pitch/sigma_0)^2 in the design sea, linear, subject to "
                      "RMS demand <= budget (Nelder-Mead on log gains)",
            "objective": float(best.fun), "demand_budget": budget.tolist(), "demand_rms": rms["demand"].tolist(),
            "predicted_ratio": rms["ratio"].tolist(), "filter_ratio": float(filter_ratio),
            "evaluations": int(evaluations), "seed": int(seed), "n_starts": int(n_starts),
            "design_encounter_omega_rad_s": w_e}
    controller = pid_controller(kp, kd, tau, None, name=name or "pd-rms-baseline", metadata=meta)
    return BaselineTuning(controller=controller, objective=float(best.fun), evaluations=evaluations)
