"""The scaled generalised plant of the WPC μ design (paper §4, Fig. 7; SPEC §6).

Generalised plant (signal order as :mod:`ridecontrol.robust.musyn` expects)::

    inputs  [w_Δ (8), d̂ (2), n̂ (2), u (2)]
    outputs [z_Δ (8), e_p (2), e_u (2), y (2)]

    motion = G_Δ(u) + W_d d̂          (the paper's y = C x₁ + ω, ω = C x₂)
    e_p    = W_p motion               (weighted heave, pitch)
    e_u    = W_r u                    (weighted F_u, M_u)
    y      = motion + W_n n̂           (measured heave, pitch)

``G_Δ`` is the exact LFT of the eight perturbed coefficients
(:mod:`ridecontrol.uncertainty.lft`); Δ = blockdiag(δ1 … δ8 real, Δ_p 4×4 complex)
for robust performance. Internally the plant is scaled (control inputs by the
actuator authority, measurements and states by the wave-induced motion, each Δ
channel balanced) so the Riccati equations of the K-step are well conditioned;
:meth:`GeneralisedPlant.physical_controller` returns a controller designed on it in
physical units: ``[heave m, pitch rad] → [F_u N, M_u N m]``, ``u = K y``.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import control
import numpy as np

from ..errors import require_range
from ..model.dofs import CONTROL_INPUTS, MOTIONS
from ..model.coefficients import HeavePitchCoefficients
from ..model.statespace import vessel_statespace
from ..robust.hinf import hinf_synthesis
from ..uncertainty.lft import COEFFICIENT_NAMES, N_DELTA, ParameterBox, UncertainPlant, parameter_box, uncertain_plant
from .case import DesignCase
from .weights import ActuatorAuthority, DesignWeights, DisturbanceBand, STATIC_FLOOR, design_weights, objective_weight

__all__ = ["DELTA_INPUTS", "DELTA_OUTPUTS", "GeneralisedPlant", "N_CON", "N_MEAS", "design_frequency_grid",
           "generalised_plant", "weighted_generalised_plant"]

logger = logging.getLogger(__name__)

N_PERF_IN: int = 4   # d̂ (2), n̂ (2)
N_MEAS: int = len(MOTIONS)
N_CON: int = len(CONTROL_INPUTS)
#: Signals of the Δ channels (the names :meth:`UncertainPlant.statespace` gives them).
DELTA_INPUTS: tuple[str, ...] = tuple(f"w_{n}" for n in COEFFICIENT_NAMES)
DELTA_OUTPUTS: tuple[str, ...] = tuple(f"z_{n}" for n in COEFFICIENT_NAMES)


@dataclass(frozen=True)
class GeneralisedPlant:
    """Scaled generalised plant of the WPC design and how to undo its scaling.

    Parameters
    ----------
    P : control.StateSpace
        Inputs ``[w_Δ (8), d̂ (2), n̂ (2), ũ (2)]``, outputs ``[z_Δ (8), e_p, e_u, ỹ]``.
    u_scale, y_scale : ndarray, shape (2,)
        ``u = diag(u_scale) ũ`` [N, N m], ``y = diag(y_scale) ỹ`` [m, rad].
    box : ParameterBox
        The parameter box of the Δ channels.
    weights : DesignWeights
        The weights used.
    performance_scale : float
        α the performance outputs were divided by.
    n_performance : int
        Number of weighted-motion outputs ``e_p`` (2 heave/pitch, 1 point MSI).
    objective : str
        The design objective (:func:`ridecontrol.design.weights.objective_weight`).
    """

    P: control.StateSpace
    u_scale: np.ndarray
    y_scale: np.ndarray
    box: ParameterBox
    weights: DesignWeights
    performance_scale: float = 1.0
    n_performance: int = 2
    objective: str = "motions"

    @property
    def nominal(self) -> control.StateSpace:
        """The plant without the Δ channels (Δ = 0): inputs ``[d̂, n̂, ũ]``, outputs ``[e_p, e_u, ỹ]``."""
        P = self.P
        return P[[o for o in P.output_labels if o not in DELTA_OUTPUTS],
                 [i for i in P.input_labels if i not in DELTA_INPUTS]]

    @property
    def blocks_rs(self) -> list[list[int]]:
        """Structure of the uncertainty alone: eight real scalars."""
        return [[-1, 0]] * N_DELTA

    @property
    def blocks_rp(self) -> list[list[int]]:
        """Robust-performance structure: eight real scalars and the 4×(e_p + 2) performance block."""
        return [[-1, 0]] * N_DELTA + [[N_PERF_IN, self.n_performance + 2]]

    def physical_controller(self, K_scaled: control.StateSpace) -> control.StateSpace:
        """Controller in physical units from one designed on the scaled plant: ``U K̃ Y⁻¹``.

        Parameters
        ----------
        K_scaled : control.StateSpace
            Controller of the scaled plant, ``ũ = K̃ ỹ``.

        Returns
        -------
        control.StateSpace
            ``[heave m, pitch rad] → [F_u N, M_u N m]``.
        """
        a, b, c, d = (np.asarray(m, dtype=float) for m in (K_scaled.A, K_scaled.B, K_scaled.C, K_scaled.D))
        return control.ss(a, b / self.y_scale[None, :], self.u_scale[:, None] * c,
                          self.u_scale[:, None] * d / self.y_scale[None, :],
                          inputs=list(MOTIONS), outputs=list(CONTROL_INPUTS))

    def scaled_controller(self, K: control.StateSpace) -> control.StateSpace:
        """Inverse of :meth:`physical_controller`: ``U⁻¹ K Y``.

        Parameters
        ----------
        K : control.StateSpace
            Controller in physical units.

        Returns
        -------
        control.StateSpace
            The controller of the scaled plant (same signal names, scaled units).
        """
        a, b, c, d = (np.asarray(m, dtype=float) for m in (K.A, K.B, K.C, K.D))
        return control.ss(a, b * self.y_scale[None, :], c / self.u_scale[:, None],
                          d * self.y_scale[None, :] / self.u_scale[:, None],
                          inputs=list(MOTIONS), outputs=list(CONTROL_INPUTS))


def generalised_plant(plant: UncertainPlant, weights: DesignWeights, band: DisturbanceBand,
                      authority: ActuatorAuthority, performance_scale: float = 1.0,
                      performance: tuple[control.StateSpace, np.ndarray, str] | None = None) -> GeneralisedPlant:
    """Assemble the scaled generalised plant of the module docstring.

    Parameters
    ----------
    plant : UncertainPlant
        LFT of the uncertain heave/pitch model.
    weights : DesignWeights
        ``W_d, W_n, W_p, W_r``.
    band : DisturbanceBand
        Used for the measurement and state scaling (significant amplitudes, centres).
    authority : ActuatorAuthority
        Used for the control-input scaling.
    performance_scale : float
        α > 0: the performance outputs ``e_p, e_u`` are divided by α (``W_p/α, W_r/α``).
        Scaling both performance weights together leaves the nominal H∞ problem's
        optimal controller unchanged and only sets how performance trades against the
        Δ channels in robust performance (see :func:`ridecontrol.design.mu_design.design_mu_controller`).
    performance : (control.StateSpace, numpy.ndarray, str), optional
        ``(W, S, objective)``: performance weight acting on ``S [heave, pitch]``
        (:func:`ridecontrol.design.weights.objective_weight`) in place of ``weights.Wp``.

    Returns
    -------
    GeneralisedPlant
        The plant and its scalings.
    """
    performance_scale = require_range("performance_scale", performance_scale, 0.0, None, low_inclusive=False)
    u_scale = np.array([authority.max_force, authority.max_moment])
    y_scale = band.amplitude.copy()
    vessel = _balance_delta_channels(_scaled_vessel(plant, u_scale, y_scale, float(band.centre.mean())))
    wp, select, objective = (weights.Wp, np.eye(2), "motions") if performance is None else performance
    realised = _scaled_weights(weights, wp, select, u_scale, y_scale)
    A, B, C, D = _assemble(vessel, realised)
    ne = int(wp.noutputs)
    # e_p and e_u are the rows between the Δ outputs and the measurements.
    C[N_DELTA:N_DELTA + ne + N_CON] /= performance_scale
    D[N_DELTA:N_DELTA + ne + N_CON] /= performance_scale
    inputs, outputs = _signal_names(ne, objective)
    P = control.ss(A, B, C, D, inputs=inputs, outputs=outputs)
    return GeneralisedPlant(P=P, u_scale=u_scale, y_scale=y_scale, box=plant.box, weights=weights,
                            performance_scale=performance_scale, n_performance=ne, objective=objective)


def _signal_names(n_performance: int, objective: str) -> tuple[list[str], list[str]]:
    """Input and output names of the generalised plant (module docstring)."""
    motions, controls = list(MOTIONS), list(CONTROL_INPUTS)
    performance = {"motions": [f"e_{m}" for m in motions], "blend": [f"e_{m}" for m in motions] + ["e_msi"]
                   }.get(objective, [f"e_{objective}[{i}]" for i in range(n_performance)])
    inputs = list(DELTA_INPUTS) + [f"d_{m}" for m in motions] + [f"n_{m}" for m in motions] + controls
    outputs = list(DELTA_OUTPUTS) + performance + [f"e_{u}" for u in controls] + motions
    return inputs, outputs


@dataclass(frozen=True)
class _ScaledVessel:
    """The uncertain vessel in scaled units, its blocks picked by signal name."""

    a: np.ndarray      # state matrix, states x = T x̃ motion-sized
    b_w: np.ndarray    # from the Δ inputs
    b_u: np.ndarray    # from the scaled control ũ
    c_z: np.ndarray    # to the Δ outputs
    c_y: np.ndarray    # to the scaled measurement ỹ
    d_zw: np.ndarray
    d_zu: np.ndarray


def _scaled_vessel(plant: UncertainPlant, u_scale: np.ndarray, y_scale: np.ndarray,
                   centre: float) -> _ScaledVessel:
    """The vessel LFT without its wave-force inputs, with ``u = U ũ``, ``ỹ = y / y_scale`` and states ``x = T x̃``."""
    G = plant.statespace()
    w, z, u, y = list(DELTA_INPUTS), list(DELTA_OUTPUTS), list(CONTROL_INPUTS), list(MOTIONS)
    t = np.concatenate([y_scale * centre, y_scale])
    return _ScaledVessel(a=G.A / t[:, None] * t[None, :],
                         b_w=G[:, w].B / t[:, None], b_u=G[:, u].B / t[:, None] * u_scale[None, :],
                         c_z=G[z, :].C * t[None, :], c_y=G[y, :].C * t[None, :] / y_scale[:, None],
                         d_zw=G[z, w].D, d_zu=G[z, u].D * u_scale[None, :])


def _balance_delta_channels(g: _ScaledVessel) -> _ScaledVessel:
    """Balance each Δ channel: ``z_i → z_i/c_i``, ``w_i → c_i w_i'`` leaves ``w = δ z`` unchanged."""
    row = np.linalg.norm(np.hstack([g.c_z, g.d_zu]), axis=1)
    col = np.linalg.norm(g.b_w, axis=0)
    c = np.sqrt(np.where((row > 0) & (col > 0), row / np.where(col > 0, col, 1.0), 1.0))
    return _ScaledVessel(a=g.a, b_w=g.b_w * c[None, :], b_u=g.b_u, c_z=g.c_z / c[:, None], c_y=g.c_y,
                         d_zw=g.d_zw * c[None, :] / c[:, None], d_zu=g.d_zu / c[:, None])


@dataclass(frozen=True)
class _ScaledWeights:
    """Realisations of ``W_d, W_p, W_r`` and the gain ``W_n`` in the scaled units of :class:`_ScaledVessel`."""

    d: tuple[np.ndarray, np.ndarray, np.ndarray]               # W_d: A, B, C (output in units of ỹ)
    p: tuple[np.ndarray, np.ndarray, np.ndarray]               # W_p: A, B, C (input: the physical motion)
    r: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]   # W_r: A, B, C, D (input: the physical u)
    n: np.ndarray                                              # W_n in units of ỹ


def _scaled_weights(weights: DesignWeights, wp: control.StateSpace, select: np.ndarray, u_scale: np.ndarray,
                    y_scale: np.ndarray) -> _ScaledWeights:
    """The design weights acting on the scaled signals."""
    wd, wr = weights.Wd, weights.Wr
    ad, bd, cd = (np.asarray(m, dtype=float) for m in (wd.A, wd.B, wd.C))
    ap, bp, cp = (np.asarray(m, dtype=float) for m in (wp.A, wp.B, wp.C))
    ar, br, cr, dr = (np.asarray(m, dtype=float) for m in (wr.A, wr.B, wr.C, wr.D))
    cd = cd / y_scale[:, None]   # disturbance in units of the scaled motion
    bp = (bp @ select) * y_scale[None, :]   # W_p acts on (a combination of) the physical motion
    return _ScaledWeights(d=(ad, bd, cd), p=(ap, bp, cp), r=_on_scaled_input(ar, br, cr, dr, u_scale),
                          n=weights.Wn / y_scale[:, None])


def _on_scaled_input(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, u_scale: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``W_r diag(u_scale)`` (W_r acts on the physical u = diag(u_scale) ũ), state-balanced.

    The input scaling alone would leave ``B`` about ``u_scale`` (10⁵–10⁷) times larger
    than ``C``; the diagonal state similarity ``x → diag(t) x`` with
    ``t_j = sqrt(‖B_j‖/‖C_j‖)`` evens them out without changing the transfer function
    (for the one-state-per-channel lead it is the historical ``sqrt(u_scale)`` split).
    """
    b = b * u_scale[None, :]
    row, col = np.linalg.norm(b, axis=1), np.linalg.norm(c, axis=0)
    t = np.sqrt(np.where((row > 0) & (col > 0), row / np.where(col > 0, col, 1.0), 1.0))
    return a * t[None, :] / t[:, None], b / t[:, None], c * t[None, :], d * u_scale[None, :]


def _assemble(g: _ScaledVessel, w: _ScaledWeights) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """State-space matrices of the generalised plant, states ``[x̃_G, x_Wd, x_Wp, x_Wr]``."""
    (ad, bd, cd), (ap, bp, cp), (ar, br, cr, dr) = w.d, w.p, w.r
    nd, ne = N_DELTA, cp.shape[0]
    ng, nwd, nwp, nwr = g.a.shape[0], ad.shape[0], ap.shape[0], ar.shape[0]
    n = ng + nwd + nwp + nwr
    ig, idd, ip, ir = (slice(0, ng), slice(ng, ng + nwd), slice(ng + nwd, ng + nwd + nwp),
                       slice(ng + nwd + nwp, n))
    iw, idh, inh, iu = slice(0, nd), slice(nd, nd + 2), slice(nd + 2, nd + 4), slice(nd + 4, nd + 6)
    oz, oe, ou, oy = slice(0, nd), slice(nd, nd + ne), slice(nd + ne, nd + ne + 2), slice(nd + ne + 2, nd + ne + 4)
    A = np.zeros((n, n))
    B = np.zeros((n, nd + 6))
    C = np.zeros((nd + ne + 4, n))
    D = np.zeros((nd + ne + 4, nd + 6))
    A[ig, ig] = g.a
    A[idd, idd] = ad
    A[ip, ig] = bp @ g.c_y
    A[ip, idd] = bp @ cd
    A[ip, ip] = ap
    A[ir, ir] = ar
    B[ig, iw] = g.b_w
    B[ig, iu] = g.b_u
    B[idd, idh] = bd
    B[ir, iu] = br
    C[oz, ig] = g.c_z
    C[oe, ip] = cp
    C[ou, ir] = cr
    C[oy, ig] = g.c_y
    C[oy, idd] = cd
    D[oz, iw] = g.d_zw
    D[oz, iu] = g.d_zu
    D[ou, iu] = dr
    D[oy, inh] = w.n
    return A, B, C, D


def design_frequency_grid(coefficients: HeavePitchCoefficients, band: DisturbanceBand, n_wide: int = 40,
                          n_band: int = 70) -> np.ndarray:
    """Frequency grid for D–K and μ analysis: wide log grid plus a dense band at the resonances.

    μ peaks of a lightly damped ship model are narrow (half-width ≈ ζ ω), so a plain
    log grid can step over them and under-report μ. The dense part spans
    ``[0.6 ω_lo, 1.6 ω_hi]`` where ``ω_lo, ω_hi`` are the lowest and highest of the
    disturbance centres and the nominal plant's damped natural frequencies, a range
    that also covers the resonances of the perturbed plants (±20 % moves them by
    roughly ±10 %).

    Parameters
    ----------
    coefficients : HeavePitchCoefficients
        Nominal model.
    band : DisturbanceBand
        Wave-induced motion band.
    n_wide, n_band : int
        Points of the wide (0.05–50 rad/s) and of the dense log grid.

    Returns
    -------
    ndarray
        Sorted unique frequencies [rad/s].
    """
    damped = np.abs(np.linalg.eigvals(vessel_statespace(coefficients).A).imag)
    marks = np.concatenate([band.centre, damped[damped > 0]])
    lo, hi = 0.6 * float(marks.min()), 1.6 * float(marks.max())
    grid = np.concatenate([np.logspace(math.log10(0.05), math.log10(50.0), n_wide),
                           np.logspace(math.log10(lo), math.log10(hi), n_band)])
    return np.unique(np.round(grid, 12))


def weighted_generalised_plant(case: DesignCase, *, uncertainty: float = 0.2,
                               performance_target: float | tuple[float, float] = 0.5,
                               authority_factor: tuple[float, float] = (1.5, 1.5),
                               performance_scale: float | None = None, performance_margin: float = 1.3,
                               disturbance_floor: float = 0.5, objective: str = "motions",
                               x_point: float | None = None, static_floor: float = STATIC_FLOOR
                               ) -> GeneralisedPlant:
    """The generalised plant of a design case, with its performance scaling α (logged at INFO).

    Parameters
    ----------
    case : DesignCase
        Design case.
    uncertainty, performance_target, authority_factor, performance_scale, performance_margin
        As :func:`ridecontrol.design.mu_design.design_mu_controller`.
    disturbance_floor : float
        ε of :func:`ridecontrol.design.weights.band_pass` (low-frequency floor of W_d).
    objective : {"motions", "bow-msi", "blend"}
        Performance channel (:func:`ridecontrol.design.weights.objective_weight`).
    x_point : float, optional
        Point [m, forward] of the MSI channel (needed unless ``objective="motions"``).
    static_floor : float
        ``φ`` of the low-frequency control weight
        (:func:`ridecontrol.design.weights.static_control_weight`); 1: none.

    Returns
    -------
    GeneralisedPlant
        The plant (μ controller and baselines are designed and compared on it).
    """
    box = parameter_box(case.coefficients, uncertainty)
    plant = uncertain_plant(box)
    weights = design_weights(case.band, case.authority, performance_target=performance_target,
                             authority_factor=authority_factor, disturbance_floor=disturbance_floor,
                             static_floor=static_floor)
    weight, select = objective_weight(objective, weights.Wp, case.band, x_point,
                                      float(np.mean(np.broadcast_to(performance_target, (2,)))))
    performance = (weight, select, objective)
    gp = generalised_plant(plant, weights, case.band, case.authority, performance=performance)
    if performance_scale is None:
        gamma_nominal = hinf_synthesis(gp.nominal, N_MEAS, N_CON).gamma
        alpha = performance_margin * gamma_nominal
        logger.info("nominal H-infinity level %.4g: performance weights scaled by 1/%.4g", gamma_nominal, alpha)
    else:
        alpha = require_range("performance_scale", performance_scale, 0.0, None, low_inclusive=False)
    return generalised_plant(plant, weights, case.band, case.authority, performance_scale=alpha,
                             performance=performance)
