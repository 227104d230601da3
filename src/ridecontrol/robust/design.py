"""μ-synthesis design of the WPC ride controller (paper §4, Fig. 7; SPEC §6).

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
the returned controller is in physical units: ``[heave m, pitch rad] → [F_u N,
M_u N m]``, ``u = K y``.

Checks reported with every design: robust stability (mixed real μ of the
Δ-channel loop), nominal performance (σ̄ of the performance channel), robust
performance (μ with the full structure), each as upper and lower bounds over
frequency, and closed-loop stability of every vertex of the parameter box.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import control
import numpy as np
import xarray as xr

from ..actuators.actuator_set import actuator_geometry
from ..constants import GRAVITY, RHO_SEAWATER
from ..controller import LinearController
from ..errors import UnstableSystemError, require_range
from ..model.dofs import CONTROL_INPUTS, MOTIONS
from ..model.statespace import HeavePitchCoefficients, vessel_statespace
from ..uncertainty.lft import COEFFICIENT_NAMES, N_DELTA, ParameterBox, UncertainPlant, parameter_box, uncertain_plant
from ..vessel.vessel import Vessel
from ..waves import SeaState, encounter_frequency, encounter_jacobian, encounter_peak_frequency, make_spectrum
from .freqresp import freqresp
from .hinf import hinf_synthesis
from .interconnect import (VertexCheck, closed_loop, closed_loop_rms, reduce_controller,
                           spectral_abscissa, vertex_check)
from .mussv import mussv
from .musyn import MusynIteration, MusynResult, musyn
from .weights import (STATIC_FLOOR, ActuatorAuthority, DesignWeights, DisturbanceBand, actuator_authority,
                      design_weights, disturbance_band, objective_weight)

__all__ = [
    "DesignCase",
    "GeneralisedPlant",
    "MuDesign",
    "design_case",
    "design_frequency_grid",
    "design_mu_controller",
    "generalised_plant",
    "mu_analysis",
    "mu_peaks",
    "static_gain_check",
    "static_rolloff",
    "weighted_generalised_plant",
]

logger = logging.getLogger(__name__)

N_PERF_IN: int = 4   # d̂ (2), n̂ (2)
N_MEAS: int = len(MOTIONS)
N_CON: int = len(CONTROL_INPUTS)
#: Signals of the Δ channels (the names :meth:`UncertainPlant.statespace` gives them).
DELTA_INPUTS: tuple[str, ...] = tuple(f"w_{n}" for n in COEFFICIENT_NAMES)
DELTA_OUTPUTS: tuple[str, ...] = tuple(f"z_{n}" for n in COEFFICIENT_NAMES)


@dataclass(frozen=True)
class DesignCase:
    """Everything the WPC design needs at one speed and sea state.

    Parameters
    ----------
    coefficients : HeavePitchCoefficients
        Constant coefficients at the design encounter frequency.
    band : DisturbanceBand
        Wave-induced heave/pitch in the encounter band.
    authority : ActuatorAuthority
        Actuator force/moment authority at the speed.
    description : dict
        Speed, sea state, spectrum, design frequency (for metadata).
    encounter_grid : ndarray or None
        Encounter frequencies of ``motion_density`` [rad/s].
    motion_density : ndarray or None
        Complex wave-induced [heave, pitch] per √(rad/s), ``RAO √S_e`` (shape (n, 2)),
        for the linear RMS prediction :func:`closed_loop_rms`.
    """

    coefficients: HeavePitchCoefficients
    band: DisturbanceBand
    authority: ActuatorAuthority
    description: dict
    encounter_grid: np.ndarray | None = None
    motion_density: np.ndarray | None = None


def design_case(vessel: Vessel, speed: float, hs: float, tp: float, *, spectrum: str = "ittc",
                design_omega: float | None = None, sea_state_number: int | None = None,
                static_stiffness: bool = True) -> DesignCase:
    """Design case of a :class:`ridecontrol.vessel.vessel.Vessel` in a head sea.

    The constant coefficients are taken at ``design_omega`` (default: the peak of the
    encounter spectrum, as the paper does), with the fluid-memory fit's static
    stiffness moved into C (``Vessel.coefficients(..., static_stiffness=True)``);
    the motion spectra use the same constant-coefficient model the controller
    is designed on.

    Parameters
    ----------
    vessel : ridecontrol.vessel.vessel.Vessel
        Vessel model (hydrodynamic data, mass, actuator layout).
    speed : float
        Forward speed [m/s], inside the vessel's data.
    hs, tp : float
        Significant wave height [m] and modal period [s].
    spectrum : str
        ``"ittc"`` or ``"jonswap"``.
    design_omega : float, optional
        Encounter frequency of the constant coefficients [rad/s].
    sea_state_number : int, optional
        NATO number, for the metadata only.
    static_stiffness : bool
        Move the fluid-memory fit's stiffness-like terms from A into C (default);
        False gives the paper's literal constant coefficients.

    Returns
    -------
    DesignCase
        The case.
    """
    vessel.check_speed(speed)
    sea = SeaState(hs=hs, tp=tp, number=sea_state_number)
    spec = make_spectrum(spectrum, sea)
    g = float(getattr(vessel, "g", GRAVITY))
    we_peak = encounter_peak_frequency(spec, speed, sea.peak_frequency, g)
    w_design = we_peak if design_omega is None else _positive("design_omega", design_omega)
    # Static stiffness of the fluid-memory fit in C (impedance at w_design unchanged): a design on the
    # frozen A(w_design) alone misses the low-frequency pitch-stiffness loss and diverges on the real plant.
    coeffs = vessel.coefficients(speed, w_design, static_stiffness=static_stiffness)
    lo, hi = vessel.omega_range
    omega = np.linspace(max(lo, 0.25 * sea.peak_frequency), min(hi, 4.0 * sea.peak_frequency), 600)
    rao = vessel.raos(omega, speed, coefficients=coeffs)
    we = encounter_frequency(omega, speed, g)
    s_wave = spec(omega)
    rao_vec = np.stack([rao[f"{m}_rao"].values for m in MOTIONS], axis=1)
    s_enc = s_wave / encounter_jacobian(omega, speed, g)
    motion_spectrum = np.abs(rao_vec) ** 2 * s_enc[:, None]
    band = disturbance_band(we, motion_spectrum)
    layout = vessel.actuator_layout
    tfoil, tab = actuator_geometry(layout)
    authority = actuator_authority(speed, layout.tfoil_x, layout.tab_x, n_tfoils=layout.n_tfoils,
                                   n_tabs=layout.n_tabs, rho=float(getattr(vessel, "rho", RHO_SEAWATER)),
                                   fin_area=tfoil.area, fin_span=tfoil.span,
                                   fin_max_angle=math.radians(min(-tfoil.fin_angle_deg[0], tfoil.fin_angle_deg[1])),
                                   tab_span=tab.span, tab_chord=tab.chord, tab_max_angle=math.radians(tab.angle_deg[1]),
                                   rate_limit=math.radians(tfoil.fin_rate_deg_s))
    description = {"vessel": str(getattr(vessel, "name", "vessel")), "speed_ms": float(speed),
                   "hs_m": float(hs), "tp_s": float(tp), "sea_state": sea_state_number,
                   "spectrum": spectrum, "design_encounter_omega_rad_s": float(w_design),
                   "encounter_peak_rad_s": float(we_peak)}
    return DesignCase(coefficients=coeffs, band=band, authority=authority, description=description,
                      encounter_grid=we, motion_density=rao_vec * np.sqrt(s_enc)[:, None])


def _positive(field: str, value: float) -> float:
    """``value`` as a float, or InputError unless it is finite and > 0."""
    return require_range(field, value, 0.0, None, low_inclusive=False)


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
        The design objective (:func:`ridecontrol.robust.weights.objective_weight`).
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
        Δ channels in robust performance (see :func:`design_mu_controller`).
    performance : (control.StateSpace, numpy.ndarray, str), optional
        ``(W, S, objective)``: performance weight acting on ``S [heave, pitch]``
        (:func:`ridecontrol.robust.weights.objective_weight`) in place of ``weights.Wp``.

    Returns
    -------
    GeneralisedPlant
        The plant and its scalings.
    """
    performance_scale = _positive("performance_scale", performance_scale)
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


def mu_analysis(gp: GeneralisedPlant, K_scaled: control.StateSpace, omega: np.ndarray) -> xr.Dataset:
    """Robust stability, nominal performance and robust performance μ curves.

    Parameters
    ----------
    gp : GeneralisedPlant
        The scaled generalised plant.
    K_scaled : control.StateSpace
        Controller on the scaled plant (``ũ = K̃ ỹ``).
    omega : ndarray
        Frequencies [rad/s].

    Returns
    -------
    xarray.Dataset
        ``rs_upper, rs_lower`` (8 real scalars on the Δ channels), ``np_upper, np_lower``
        (σ̄ of the performance channels: exact, both bounds equal), ``rp_upper, rp_lower``
        (8 real scalars + 4×4 complex block) over ``omega``.

    Raises
    ------
    UnstableSystemError
        If the nominal closed loop is not internally stable (μ would be meaningless).
    """
    cl = closed_loop(gp.P, K_scaled, N_MEAS, N_CON)
    abscissa = spectral_abscissa(cl.A)
    if abscissa >= 0.0:
        raise UnstableSystemError(f"nominal closed loop is unstable (max Re λ = {abscissa:.3g})")
    w = np.asarray(omega, dtype=float)
    n = freqresp(cl, w)
    rs = mussv(n[:, :N_DELTA, :N_DELTA], gp.blocks_rs)
    perf = np.linalg.svd(n[:, N_DELTA:, N_DELTA:], compute_uv=False)[:, 0]
    rp = mussv(n, gp.blocks_rp)
    ds = xr.Dataset(
        {
            "rs_upper": ("omega", np.asarray(rs.upper, dtype=float)),
            "rs_lower": ("omega", np.asarray(rs.lower, dtype=float)),
            "np_upper": ("omega", perf),
            "np_lower": ("omega", perf),
            "rp_upper": ("omega", np.asarray(rp.upper, dtype=float)),
            "rp_lower": ("omega", np.asarray(rp.lower, dtype=float)),
        },
        coords={"omega": ("omega", w, {"units": "rad/s", "long_name": "encounter frequency"})},
        attrs={"rs_structure": "8 real scalars (A33..B55)",
               "rp_structure": f"8 real scalars + 4x{gp.n_performance + 2} complex performance block",
               "spectral_abscissa": abscissa},
    )
    for v in ds.data_vars:
        ds[v].attrs["units"] = "1"
    return ds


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
        As :func:`design_mu_controller`.
    disturbance_floor : float
        ε of :func:`ridecontrol.robust.weights.band_pass` (low-frequency floor of W_d).
    objective : {"motions", "bow-msi", "blend"}
        Performance channel (:func:`ridecontrol.robust.weights.objective_weight`).
    x_point : float, optional
        Point [m, forward] of the MSI channel (needed unless ``objective="motions"``).
    static_floor : float
        ``φ`` of the low-frequency control weight
        (:func:`ridecontrol.robust.weights.static_control_weight`); 1: none.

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
        alpha = _positive("performance_scale", performance_scale)
    return generalised_plant(plant, weights, case.band, case.authority, performance_scale=alpha,
                             performance=performance)


@dataclass(frozen=True)
class MuDesign:
    """Result of :func:`design_mu_controller`.

    Parameters
    ----------
    controller : LinearController
        The designed controller (physical units, ``u = K y``).
    mu : xarray.Dataset
        μ curves (see :func:`mu_analysis`).
    vertices : VertexCheck
        Closed-loop stability of the 256 vertices.
    history : list of dict
        One row per D–K iteration (γ, μ bounds, order, time).
    generalised_plant : GeneralisedPlant
        The plant designed on.
    plant : UncertainPlant
        The LFT in physical units.
    case : DesignCase
        The design case.
    wall_time : float
        Seconds for the whole design.
    """

    controller: LinearController
    mu: xr.Dataset
    vertices: VertexCheck
    history: list
    generalised_plant: GeneralisedPlant
    plant: UncertainPlant
    case: DesignCase
    wall_time: float

    def peaks(self) -> dict[str, float]:
        """Peak of each μ curve over frequency (:func:`mu_peaks`).

        Returns
        -------
        dict of str to float
            ``rs_upper``, ``rs_lower``, ``np_upper``, … → peak value.
        """
        return mu_peaks(self.mu)


def mu_peaks(mu: xr.Dataset) -> dict[str, float]:
    """Peak over frequency of each μ curve of :func:`mu_analysis` (the figures a design reports).

    Parameters
    ----------
    mu : xarray.Dataset
        μ curves over ``omega``.

    Returns
    -------
    dict of str to float
        Curve name (``rs_upper``, ``rs_lower``, ``np_upper``, …) → its peak.
    """
    return {k: float(mu[k].max()) for k in mu.data_vars}


def design_mu_controller(case: DesignCase, *, uncertainty: float = 0.2,
                         performance_target: float | tuple[float, float] = 0.5,
                         authority_factor: tuple[float, float] = (1.5, 1.5), max_iter: int = 3,
                         max_dscale_order: int = 2, real: str = "complex-cover",
                         performance_scale: float | None = None, performance_margin: float = 1.3,
                         disturbance_floor: float = 0.5, omega: np.ndarray | None = None, name: str | None = None,
                         rolloff: tuple[float, float] | None = None, g_candidates: int = 3,
                         objective: str = "motions", x_point: float | None = None,
                         static_floor: float = STATIC_FLOOR) -> MuDesign:
    """Design the WPC ride controller by D–K μ-synthesis and analyse it (stages logged at INFO).

    Parameters
    ----------
    case : DesignCase
        Coefficients, disturbance band and actuator authority (:func:`design_case`).
    uncertainty : float
        Relative perturbation of the eight coefficients (0.2 = ±20 %).
    performance_target : float
        ``r`` of :func:`ridecontrol.robust.weights.design_weights`.
    authority_factor : (float, float)
        Multipliers on the simultaneous force/moment authority box (same function).
    max_iter : int
        Maximum number of D–K iterations.
    performance_scale : float, optional
        α dividing both performance weights (:func:`generalised_plant`). Default:
        ``performance_margin`` × the optimal nominal H∞ level, so that nominal
        performance sits at 1/margin and μ_RP < 1 (hence μ_RS < 1) is within reach;
        without it D–K may trade robust stability for an over-ambitious performance.
    performance_margin : float
        See ``performance_scale``.
    disturbance_floor : float
        Low-frequency floor ε of W_d relative to its peak (it also limits how much the
        controller may soften the vessel at low frequency).
    max_dscale_order : int
        Highest order of each D-scale fit (low orders keep the K-step plant small).
    real : {"mixed", "complex-cover"}
        Real blocks: ``"complex-cover"`` D–K, or ``"mixed"`` D–G–K (:func:`ridecontrol.robust.musyn.musyn`).
    rolloff : (float, float), optional
        ``(corner, floor)`` of :func:`static_rolloff` in series with the synthesised controller
        (before reduction; every reported figure includes it). Default none: ``static_floor`` does it.
    g_candidates : int
        D–G–K only (``real="mixed"``): K-steps per iteration on alternative D–G
        scalings, the best loop kept (:func:`ridecontrol.robust.musyn.musyn`).
    objective, x_point
        Performance channel: heave/pitch (``"motions"``), the ISO 2631-1 MSI-weighted vertical
        acceleration at ``x_point`` (``"bow-msi"``), or both (``"blend"``).
    static_floor : float
        ``φ`` of the static-stability control weight (:func:`ridecontrol.robust.weights.static_control_weight`).
    omega : ndarray, optional
        Frequency grid [rad/s] (default: :func:`design_frequency_grid`).
    name : str, optional
        Controller name.

    Returns
    -------
    MuDesign
        Controller, μ curves, vertex check and history.
    """
    t0 = time.perf_counter()
    gp = weighted_generalised_plant(case, uncertainty=uncertainty, performance_target=performance_target,
                                    authority_factor=authority_factor, performance_scale=performance_scale,
                                    performance_margin=performance_margin, disturbance_floor=disturbance_floor,
                                    objective=objective, x_point=x_point, static_floor=static_floor)
    grid = design_frequency_grid(case.coefficients, case.band) if omega is None else np.asarray(omega, float)
    washout = None if rolloff is None else static_rolloff(*rolloff)
    result = _synthesis(gp, grid, real=real, max_iter=max_iter, max_dscale_order=max_dscale_order,
                        g_candidates=g_candidates)
    K_scaled = _final_controller(result, washout, grid)
    K_phys = gp.physical_controller(K_scaled)
    mu, plant, vertices, static = _checks(gp, K_scaled, K_phys, case.coefficients, grid)
    metadata = {**case.description, "uncertainty": float(uncertainty), "weights": gp.weights.parameters,
                "performance_scale": float(gp.performance_scale), "mu_peaks": mu_peaks(mu),
                **_check_metadata(result, vertices, real), "objective": objective,
                "x_point_m": None if x_point is None else float(x_point), "static_gain": static,
                "rolloff": None if rolloff is None else {"corner_rad_s": float(rolloff[0]), "floor": float(rolloff[1])}}
    label = name or f"{case.description.get('vessel', 'vessel')}-mu"
    return MuDesign(controller=LinearController(K_phys, name=label, kind="mu", metadata=metadata), mu=mu,
                    vertices=vertices, history=[_history_row(h) for h in result.history], generalised_plant=gp,
                    plant=plant, case=case, wall_time=time.perf_counter() - t0)


def _synthesis(gp: GeneralisedPlant, grid: np.ndarray, *, real: str, max_iter: int, max_dscale_order: int,
               g_candidates: int) -> MusynResult:
    """The D–K (or D–G–K) iteration on the robust-performance structure of the plant."""
    logger.info("generalised plant: %d states; %s iteration (max %d)", gp.P.nstates,
                "D-G-K" if real == "mixed" else "D-K", max_iter)
    return musyn(gp.P, N_MEAS, N_CON, gp.blocks_rp, grid, max_iter=max_iter, real=real,
                 max_dscale_order=max_dscale_order, patience=2, g_candidates=g_candidates)


def _check_metadata(result: MusynResult, vertices: VertexCheck, real: str) -> dict:
    """The vertex check and what the D–K iteration did, for the controller's metadata (in the file's key order)."""
    return {"vertex_check": {"n_vertices": int(len(vertices.vertices)), "n_unstable": vertices.n_unstable,
                             "worst_spectral_abscissa": vertices.worst},
            "dk_iterations": len(result.history), "dk_controller_order": int(result.K.nstates),
            "dk_peak_mu_upper": float(result.mu), "best_iteration": int(result.best_iteration),
            "real_blocks": real}


def _checks(gp: GeneralisedPlant, K_scaled: control.StateSpace, K_phys: control.StateSpace,
            coefficients: HeavePitchCoefficients, grid: np.ndarray
            ) -> tuple[xr.Dataset, UncertainPlant, VertexCheck, dict]:
    """μ analysis, vertex check and static-gain rule of a designed controller, each logged."""
    logger.info("mu analysis of the (reduced) controller: real uncertainty as real (mixed mu)")
    mu = mu_analysis(gp, K_scaled, grid)
    plant = uncertain_plant(gp.box)
    vertices = vertex_check(plant, K_phys)
    if not vertices.all_stable:
        logger.warning("%d of %d vertex closed loops are unstable", vertices.n_unstable, len(vertices.vertices))
    static = static_gain_check(K_phys, coefficients)
    logger.info("static stability: K(0) heave %.1f %% of C33, pitch %.1f %% of C55 (%s +-%.0f %%)",
                100 * static["heave_fraction"], 100 * static["pitch_fraction"],
                "within" if static["passed"] else "OUTSIDE", 100 * static["limit"])
    return mu, plant, vertices, static


def _final_controller(result: MusynResult, washout: control.StateSpace | None, grid: np.ndarray
                      ) -> control.StateSpace:
    """The best D–K controller (scaled units), with the washout in series if asked, order-reduced."""
    logger.info("best iterate: %d (peak mu upper %.4g)", result.best_iteration, result.mu)
    K_full = result.K if washout is None else control.series(result.K, washout)  # washout after the controller
    K_scaled = reduce_controller(K_full, grid)
    logger.info("controller order %d -> %d by balanced truncation", K_full.nstates, K_scaled.nstates)
    return K_scaled


#: Limit of the static stability rule: |K(0)| on heave/pitch below this fraction of C33/C55.
STATIC_GAIN_LIMIT: float = 0.1


def static_gain_check(K: control.StateSpace, coefficients: HeavePitchCoefficients,
                      limit: float = STATIC_GAIN_LIMIT) -> dict:
    """The controller's zero-frequency heave and pitch gains against the hydrostatic stiffness.

    With ``u = K y`` a positive ``K(0)[0, 0]`` (N/m) removes that much of C33 and a
    positive ``K(0)[1, 1]`` (N m/rad) that much of C55 from the ship's restoring; the
    rule (the paper's: ride control must not undo static stability) is
    ``|K(0)[i, i]| < limit × C_ii``.

    Parameters
    ----------
    K : control.StateSpace
        Controller in physical units, ``[heave m, pitch rad] → [F_u N, M_u N m]``.
    coefficients : HeavePitchCoefficients
        Its ``stiffness`` gives C33 and C55.
    limit : float
        Allowed fraction.

    Returns
    -------
    dict
        ``heave_fraction``, ``pitch_fraction`` (signed K(0)_ii / C_ii; positive softens),
        ``limit``, ``passed`` and ``dc_gain`` (the 2×2 K(0) as nested lists).
    """
    a, b, c, d = (np.asarray(m, dtype=float) for m in (K.A, K.B, K.C, K.D))
    n = a.shape[0]
    dc = d.reshape(2, 2) - (c.reshape(2, n) @ np.linalg.solve(a.reshape(n, n), b.reshape(n, 2)) if n else 0.0)
    stiff = np.diag(np.asarray(coefficients.stiffness, dtype=float))
    frac = np.diag(dc) / stiff
    return {"heave_fraction": float(frac[0]), "pitch_fraction": float(frac[1]), "limit": float(limit),
            "passed": bool(np.all(np.abs(frac) < limit)), "dc_gain": dc.tolist()}


def static_rolloff(corner: float, floor: float) -> control.StateSpace:
    """Integral-free low-frequency roll-off (washout) ``(s + floor·a)/(s + a)`` on each control input.

    In series with the controller it scales the zero-frequency gain by ``floor``
    (``floor = 0``: a washout ``s/(s + a)``, no static gain at all) and leaves
    frequencies well above ``a`` nearly unchanged (phase lead ≈ a/ω rad).

    Parameters
    ----------
    corner : float
        ``a`` [rad/s] (> 0).
    floor : float
        Zero-frequency gain, in [0, 1].

    Returns
    -------
    control.StateSpace
        2×2 diagonal filter.
    """
    corner = _positive("corner", corner)
    floor = require_range("floor", floor, 0.0, 1.0)
    a = corner * np.eye(2)
    return control.ss(-a, (floor - 1.0) * a, np.eye(2), np.eye(2))


def _history_row(h: MusynIteration) -> dict:
    """One D–K iteration as a plain dict."""
    return {"iteration": int(h.iteration), "gamma": float(h.gamma), "mu_upper": float(h.mu_upper),
            "mu_lower": float(h.mu_lower), "controller_order": int(h.controller_order),
            "stable": bool(h.stable), "wall_time": float(h.wall_time)}
