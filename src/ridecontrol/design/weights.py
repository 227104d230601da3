"""Weights of the WPC ride-control design (paper §4, Fig. 7; SPEC §6), derived from physics.

Three weights shape the generalised plant (``ridecontrol.design.plant``):

``W_d`` — wave-induced motion (output disturbance, the paper's ω = C x₂)
    A diagonal second-order band-pass per dof,
    ``W_d,k(s) = a_k (2ζ_k ω_k s + ε ω_k²) / (s² + 2ζ_k ω_k s + ω_k²)``, peak gain ≈ ``a_k``
    at ``ω_k``. ``a_k`` is the significant amplitude ``2σ_k`` of the wave-induced
    heave [m] / pitch [rad] in the design sea state, ``ω_k`` the peak of the motion
    spectrum in encounter frequency and ``2ζ_k ω_k`` its half-power bandwidth, so
    that a unit normalised disturbance is the typical wave-induced motion. The floor
    ε (default 0.5) keeps the weight's zero off s = 0 (see :func:`band_pass`) and
    stands for the long-wave limit of the motion per unit wave (heave RAO → 1, pitch
    → k a), which is not zero; it also limits how far the controller may soften the
    vessel at low frequency. Simulated at wpc86, 41 kn, SSN 5: ε = 0.1 / 0.5 / 1
    gave RMS pitch −34.4 / −37.4 / −39.2 % and heave −27.9 / −28.5 / −28.5 %, with
    the low-frequency softening (DC gain of K over C55) 0.81 / 0.56 / 0.46 (measured
    before the static control weight below).

``W_n`` — sensor noise
    Constant: 1 cm heave, 0.05° pitch (a marine motion reference unit); it also makes
    the measurement channel regular for the H∞ K-step.

``W_p`` — performance on heave and pitch
    ``W_p,k(s) = 1/(r a_k) · ω_p / (s + ω_p)`` with ``ω_p = 3 max_k ω_k``: a unit
    weighted output means the residual motion is the fraction ``r`` (the
    performance target) of the uncontrolled motion. The low-pass corner lets the
    requirement fade above the encounter band, where there is no wave energy and
    the actuators cannot act; ``W_p W_d`` is a band-pass on the encounter band.

``W_r`` — control effort against actuator authority
    ``W_r,i(s) = 1/u_max,i · (s/ω_r + 1)/(s/(N ω_r) + 1)``. ``u_max`` comes from the
    force and moment the two T-foils and two trim tabs can produce at the speed
    (lift ``½ρ A C_L U²`` at full deflection, paper eq. 3): since the same four
    surfaces make both, the authority a decoupled demand can count on is the
    largest rectangle ``|F_u| ≤ a, |M_u| ≤ b`` reachable in all four corners
    (:func:`inscribed_force_moment_box`), times a calibration factor
    (``authority_factor``). A fin of range ``±α_max`` and rate limit ``α̇_max`` can
    follow a sinusoid of full amplitude only up to ``ω_r = α̇_max/α_max``; above it
    the achievable amplitude falls as ``α̇_max/ω``, so the weight rises with a zero
    at ``ω_r``. The far pole ``N ω_r`` only makes the weight proper.
    **Static stability** (the paper's rule that the ride control must not undo the
    ship's restoring): ``W_r`` is multiplied by the low-frequency control weight
    ``(s + a)/(s + φ a)`` (:func:`static_control_weight`), ``a`` = 0.1 × the lower
    of the band centres, ``φ`` = 0.02 (``static_floor``): below ``φ a`` the control
    effort costs ``1/φ`` = 50 times more, so the controller's zero-frequency gain is
    driven well below the 10 %-of-C33/C55 limit of
    :func:`ridecontrol.design.static_gain.static_gain_check`, while the encounter band
    (above ``10 a``) sees the weight within 0.5 %. Without it D–K returns a
    controller whose K(0) removes 50 % of C33 and 68 % of C55 (wpc86, 41 kn, SSN 5):
    ``W_p W_d`` is small there, so the K-step leaves the static gain free and it
    lands on the softening side. ``static_floor = 1`` is the historical design.

Lift models: the simulator's (:mod:`ridecontrol.actuators.lift`), so that the design
and the simulation see one lift law. T-foil fin lift slope: the slope at zero
effective angle of the default T-foil lift curve (NACA 2412 section slope 0.105 /deg,
Whicker–Fehlner aspect-ratio correction with its cross-flow term;
:func:`ridecontrol.actuators.lift.tfoil_lift_slope`, 3.033 /rad for wpc86's fin);
trim tab from Savitsky & Brown (1976), ``ΔL = 0.046 δ[deg] σ L_f b ½ρU²`` with σ = 1.
The tabs deflect 0…15° only, so about their mid position they give ±half of their
full-deflection lift.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import control
import numpy as np

from ..actuators.lift import SAVITSKY_BROWN_PER_DEG, tfoil_lift_slope
from ..constants import RHO_SEAWATER
from ..errors import InputError, require_range
from ..model.particulars import WPC86_DESCRIPTION

_TFOIL, _TAB = WPC86_DESCRIPTION.tfoil, WPC86_DESCRIPTION.tab  # defaults: wpc86.toml

__all__ = [
    "ActuatorAuthority",
    "DesignWeights",
    "DisturbanceBand",
    "actuator_authority",
    "band_pass",
    "inscribed_force_moment_box",
    "design_weights",
    "disturbance_band",
    "msi_weight",
    "objective_weight",
    "static_control_weight",
]

STATIC_CORNER_FRACTION: float = 0.1
"""Corner ``a`` of :func:`static_control_weight` as a fraction of the lower wave-band centre."""

STATIC_FLOOR: float = 0.02
"""Default ``φ`` of :func:`static_control_weight` (1 = no static weight, the historical design)."""

#: ISO 2631-1:1997 Table 3, weighting Wf (motion sickness, vertical): band limits f1, f2 [Hz],
#: a–v transition f4 [Hz], Q4, upward step f5, Q5, f6, Q6 (f3 = ∞).
ISO_WF = {"f1": 0.08, "f2": 0.63, "f4": 0.25, "q4": 0.86, "f5": 0.0625, "q5": 0.80, "f6": 0.1, "q6": 0.80}
#: Design objectives: heave/pitch motions, the MSI-weighted vertical acceleration at a point, or both.
OBJECTIVES: tuple[str, ...] = ("motions", "bow-msi", "blend")

@dataclass(frozen=True)
class ActuatorAuthority:
    """Largest heave force and pitch moment the ride-control surfaces can produce.

    Parameters
    ----------
    max_force : float
        Heave force amplitude [N]: all fins at ±α_max plus all tabs about mid deflection.
    max_moment : float
        Pitch moment amplitude [N m] with the fins and tabs acting in opposition.
    rate_bandwidth : float
        ``α̇_max / α_max`` of the fins [rad/s]: above it the rate limit caps the amplitude.
    fin_force, tab_force : float
        Force amplitude of all fins / all tabs (about mid deflection) [N].
    fin_lift_slope : float
        Finite-span fin lift slope used [1/rad].
    box_force, box_moment : float
        Half-sides of the largest-area rectangle ``|F_u| ≤ box_force, |M_u| ≤ box_moment``
        that fins and tabs can produce simultaneously in every corner [N, N m]: the
        authority a decoupled force/moment demand can count on.
    """

    max_force: float
    max_moment: float
    rate_bandwidth: float
    fin_force: float
    tab_force: float
    fin_lift_slope: float
    box_force: float
    box_moment: float


def actuator_authority(speed: float, tfoil_x: float, tab_x: float, *, n_tfoils: int = 2, n_tabs: int = 2,
                       rho: float = RHO_SEAWATER, fin_area: float = _TFOIL.area, fin_span: float = _TFOIL.span,
                       fin_max_angle: float = math.radians(_TFOIL.fin_angle_deg[1]), tab_span: float = _TAB.span,
                       tab_chord: float = _TAB.chord, tab_max_angle: float = math.radians(_TAB.angle_deg[1]),
                       rate_limit: float = math.radians(_TFOIL.fin_rate_deg_s)) -> ActuatorAuthority:
    """Actuator authority of T-foils and trim tabs at a forward speed (paper eq. 3, SPEC §5).

    Parameters
    ----------
    speed : float
        Forward speed [m/s], > 0.
    tfoil_x, tab_x : float
        Longitudinal positions of the T-foil and trim-tab centres of lift [m] (body axes).
    n_tfoils, n_tabs : int
        Number of T-foils and tabs.
    rho : float
        Water density [kg/m³].
    fin_area, fin_span : float
        Planform area [m²] and span [m] of one T-foil fin.
    fin_max_angle, tab_max_angle : float
        Deflection range: fin ±fin_max_angle, tab 0…tab_max_angle [rad].
    tab_span, tab_chord : float
        Span and chord of one trim tab [m].
    rate_limit : float
        Servo rate limit [rad/s].

    Returns
    -------
    ActuatorAuthority
        Force/moment amplitudes and the rate bandwidth.
    """
    require_range("speed", speed, 0.0, None, low_inclusive=False, unit="m/s")
    q = 0.5 * rho * speed**2
    slope = tfoil_lift_slope(fin_span**2 / fin_area)
    fin_force = n_tfoils * q * fin_area * slope * fin_max_angle
    tab_force = n_tabs * SAVITSKY_BROWN_PER_DEG * math.degrees(tab_max_angle / 2.0) * tab_chord * tab_span * q
    # M = −x F: fins forward and tabs aft add up when pushed in opposite directions.
    max_moment = abs(tfoil_x) * fin_force + abs(tab_x) * tab_force
    box_force, box_moment = inscribed_force_moment_box(fin_force, tab_force, tfoil_x, tab_x)
    return ActuatorAuthority(max_force=fin_force + tab_force, max_moment=max_moment,
                             rate_bandwidth=rate_limit / fin_max_angle, fin_force=fin_force,
                             tab_force=tab_force, fin_lift_slope=slope, box_force=box_force,
                             box_moment=box_moment)


def inscribed_force_moment_box(fin_force: float, tab_force: float, tfoil_x: float,
                               tab_x: float) -> tuple[float, float]:
    """Largest-area rectangle of (F, M) demands reachable with ``|F_T| ≤ fin_force``, ``|F_F| ≤ tab_force``.

    With ``F = F_T + F_F`` and ``M = −x_T F_T − x_F F_F``:
    ``F_T = (M + x_F F)/(x_F − x_T)``, ``F_F = −(M + x_T F)/(x_F − x_T)``. The corner
    ``(±a, ±b)`` needs ``|x_F| a + b ≤ L fin_force`` and ``|x_T| a + b ≤ L tab_force``
    (``L = |x_T − x_F|``); the area ``a b`` is maximised over these two half-planes.

    Parameters
    ----------
    fin_force, tab_force : float
        Force amplitudes of all fins and all tabs [N].
    tfoil_x, tab_x : float
        Their longitudinal positions [m] (must differ).

    Returns
    -------
    (float, float)
        Half-sides ``a`` [N] and ``b`` [N m].
    """
    lever = abs(tfoil_x - tab_x)
    if lever <= 0:
        raise InputError("tab_x", "T-foil and trim tab must be at different longitudinal positions")
    constraints = [(abs(tab_x), lever * fin_force), (abs(tfoil_x), lever * tab_force)]  # k a + b <= c

    def feasible(a: float, b: float) -> bool:
        return all(k * a + b <= c * (1 + 1e-12) for k, c in constraints)

    candidates = [(c / (2 * k), c / 2) for k, c in constraints if k > 0]
    (k1, c1), (k2, c2) = constraints
    if k1 != k2:
        a = (c1 - c2) / (k1 - k2)
        candidates.append((a, c1 - k1 * a))
    best = max(((a, b) for a, b in candidates if a > 0 and b > 0 and feasible(a, b)),
               key=lambda ab: ab[0] * ab[1])
    return float(best[0]), float(best[1])


@dataclass(frozen=True)
class DisturbanceBand:
    """Band-pass description of the wave-induced heave and pitch in encounter frequency.

    Parameters
    ----------
    centre : ndarray, shape (2,)
        Peak encounter frequency of the heave and pitch motion spectra [rad/s].
    damping : ndarray, shape (2,)
        ζ of each band-pass: half-power bandwidth / (2 centre).
    amplitude : ndarray, shape (2,)
        Significant amplitudes 2σ of heave [m] and pitch [rad].
    """

    centre: np.ndarray
    damping: np.ndarray
    amplitude: np.ndarray

    def __post_init__(self) -> None:
        for name in ("centre", "damping", "amplitude"):
            v = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if v.shape != (2,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
                raise InputError(name, f"expected two positive finite values (heave, pitch), got {v.tolist()}")
            object.__setattr__(self, name, v)


def disturbance_band(encounter_omega: np.ndarray, motion_spectrum: np.ndarray) -> DisturbanceBand:
    """Fit the band-pass description to motion spectra on an encounter-frequency grid.

    Parameters
    ----------
    encounter_omega : ndarray, shape (n,)
        Ascending encounter frequencies [rad/s].
    motion_spectrum : ndarray, shape (n, 2)
        One-sided spectra of heave [m² s/rad] and pitch [rad² s/rad].

    Returns
    -------
    DisturbanceBand
        Peak, half-power damping and significant amplitude ``2√m0`` of each dof.
    """
    w = np.asarray(encounter_omega, dtype=float)
    s = np.asarray(motion_spectrum, dtype=float)
    if w.ndim != 1 or s.shape != (w.size, 2) or w.size < 5 or np.any(np.diff(w) <= 0):
        raise InputError("motion_spectrum", "expected an ascending grid of >= 5 frequencies and spectra of shape (n, 2)")
    centre, damping, amplitude = [], [], []
    for k in range(2):
        sk = s[:, k]
        i = int(np.argmax(sk))
        above = sk >= 0.5 * sk[i]
        lo = w[:i + 1][~above[:i + 1]].max(initial=w[0])
        hi = w[i:][~above[i:]].min(initial=w[-1])
        centre.append(w[i])
        damping.append(max((hi - lo) / (2.0 * w[i]), 0.05))
        amplitude.append(2.0 * math.sqrt(float(np.trapezoid(sk, w))))
    return DisturbanceBand(np.array(centre), np.array(damping), np.array(amplitude))


def band_pass(gain: float, centre: float, damping: float, floor: float = 0.0) -> control.StateSpace:
    """Second-order band-pass ``gain (2ζω₀ s + ε ω₀²) / (s² + 2ζω₀ s + ω₀²)``.

    Peak ≈ ``gain`` at ω₀; ``ε = floor`` is the gain at ω = 0 relative to ``gain``.

    Parameters
    ----------
    gain, centre, damping : float
        Peak gain, centre frequency [rad/s] and ζ.
    floor : float
        ε ≥ 0: a small low-frequency floor moves the weight's zero off s = 0; without
        it the H∞ controller places a pole next to that imaginary-axis zero (a very
        slow closed-loop mode).

    Returns
    -------
    control.StateSpace
        SISO realisation.
    """
    a = np.array([[0.0, 1.0], [-centre**2, -2.0 * damping * centre]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[gain * floor * centre**2, gain * 2.0 * damping * centre]])
    return control.ss(a, b, c, 0.0)


@dataclass(frozen=True)
class DesignWeights:
    """The weights of the generalised plant (see module docstring).

    Parameters
    ----------
    Wd : control.StateSpace
        2×2 disturbance shaping, normalised disturbance → wave-induced [heave, pitch].
    Wn : ndarray, shape (2, 2)
        Constant sensor-noise amplitudes [m, rad] (diagonal).
    Wp : control.StateSpace
        2×2 performance weight on [heave, pitch].
    Wr : control.StateSpace
        2×2 control weight on [F_u, M_u].
    parameters : dict
        The numbers the weights were built from (for controller metadata).
    """

    Wd: control.StateSpace
    Wn: np.ndarray
    Wp: control.StateSpace
    Wr: control.StateSpace
    parameters: dict


def design_weights(band: DisturbanceBand, authority: ActuatorAuthority, *,
                   performance_target: float | Sequence[float] = 0.5,
                   noise: Sequence[float] = (0.01, math.radians(0.05)),
                   authority_factor: Sequence[float] = (1.5, 1.5), roll_off: float = 100.0,
                   disturbance_floor: float = 0.5, static_floor: float = STATIC_FLOOR) -> DesignWeights:
    """Build ``W_d``, ``W_n``, ``W_p`` and ``W_r`` from the sea state and the actuators.

    Parameters
    ----------
    band : DisturbanceBand
        Wave-induced motion in the encounter band.
    authority : ActuatorAuthority
        Actuator force/moment amplitudes and rate bandwidth.
    performance_target : float or (float, float)
        ``r``: residual motion, as a fraction of the uncontrolled one, that makes the
        weighted performance output 1 (0 < r ≤ 1); one value or (heave, pitch).
    noise : (float, float)
        Sensor noise amplitudes of heave [m] and pitch [rad] (defaults: 1 cm and
        0.05°, a marine motion reference unit).
    authority_factor : (float, float)
        Multipliers ``s_i`` on the simultaneous force/moment authority
        (:attr:`ActuatorAuthority.box_force`, ``box_moment``) that set ``u_max``. The
        H∞ bound treats the normalised disturbance as a worst-case sinusoid of the
        significant amplitude, which over-states the demand of a band-limited sea.
        The default 1.5 was chosen with the closed-loop simulator (wpc86, 41 kn,
        SSN 5, 1800 s, rate-limited actuators, exact allocator): factors 1 / 1.5 / 3
        gave RMS pitch −21 / −34 / −38 % and heave −16 / −28 / −37 %, with 0.2 / 20 /
        62 % of the allocation steps unreachable; 1.5 meets the issue-5 goals while
        most demands stay within the rate-limited actuators (docs/robust-design.md).
    roll_off : float
        ``N``: the control weight's far pole sits at ``N ω_r``.
    disturbance_floor : float
        ε of :func:`band_pass`: low-frequency floor of ``W_d`` relative to its peak.
    static_floor : float
        ``φ`` in (0, 1] of the low-frequency control weight :func:`static_control_weight`
        in series with each ``W_r,i`` (corner :data:`STATIC_CORNER_FRACTION` × the lower
        band centre); 1 leaves ``W_r`` as the plain lead (the historical design).

    Returns
    -------
    DesignWeights
        The weights and their parameters.
    """
    target, noise, share = _checked_pairs(performance_target, noise, authority_factor)
    require_range("roll_off", roll_off, 1.0, None, low_inclusive=False)
    require_range("disturbance_floor", disturbance_floor, 0.0, 1.0)
    require_range("static_floor", static_floor, 0.0, 1.0, low_inclusive=False)
    wd = control.append(*(band_pass(band.amplitude[k], band.centre[k], band.damping[k], disturbance_floor)
                          for k in range(2)))
    w_perf = 3.0 * float(band.centre.max())
    wp = control.append(*(control.ss(-w_perf, 1.0, w_perf / (target[k] * band.amplitude[k]), 0.0)
                          for k in range(2)))
    u_max = share * np.array([authority.box_force, authority.box_moment])
    w_r = authority.rate_bandwidth
    static_corner = STATIC_CORNER_FRACTION * float(band.centre.min())
    wr = control.append(*(_control_weight(1.0 / u_max[i], w_r, roll_off * w_r, static_corner, static_floor)
                          for i in range(2)))
    parameters = {
        "disturbance_centre_rad_s": band.centre.tolist(),
        "disturbance_damping": band.damping.tolist(),
        "disturbance_amplitude": band.amplitude.tolist(),
        "performance_target": target.tolist(),
        "performance_corner_rad_s": w_perf,
        "noise": noise.tolist(),
        "authority_factor": share.tolist(),
        "u_max": u_max.tolist(),
        "rate_bandwidth_rad_s": w_r,
        "roll_off": float(roll_off),
        "disturbance_floor": float(disturbance_floor),
        "static_corner_rad_s": static_corner,
        "static_floor": float(static_floor),
        "authority": {k: float(v) for k, v in asdict(authority).items()},
    }
    return DesignWeights(Wd=wd, Wn=np.diag(noise), Wp=wp, Wr=wr, parameters=parameters)


def _checked_pairs(performance_target: float | Sequence[float], noise: Sequence[float],
                   authority_factor: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (heave, pitch) pairs of :func:`design_weights` as arrays, each within its range."""
    target = np.broadcast_to(np.asarray(performance_target, dtype=float), (2,)).copy()
    if np.any(~np.isfinite(target)) or np.any(target <= 0) or np.any(target > 1):
        raise InputError("performance_target", f"must be in (0, 1] (one value or heave, pitch), got {target.tolist()}")
    noise = np.asarray(noise, dtype=float)
    share = np.asarray(authority_factor, dtype=float)
    if noise.shape != (2,) or np.any(~np.isfinite(noise)) or np.any(noise <= 0):
        raise InputError("noise", f"expected two positive amplitudes (heave m, pitch rad), got {noise.tolist()}")
    if share.shape != (2,) or np.any(~np.isfinite(share)) or np.any(share <= 0) or np.any(share > 10):
        raise InputError("authority_factor", f"expected two factors in (0, 10], got {share.tolist()}")
    return target, noise, share


def static_control_weight(corner: float, floor: float) -> control.StateSpace:
    """Low-frequency control weight ``(s + a)/(s + φ a)``: gain ``1/φ`` at s = 0, → 1 above ``a``.

    In series with ``W_r`` it makes zero-frequency control effort ``1/φ`` times dearer, so
    that the H∞ K-step cannot leave the controller's static gain free (the paper's
    static-stability rule, checked by :func:`ridecontrol.design.static_gain.static_gain_check`).
    Unlike a washout in series with the controller, it penalises the control signal
    itself, which the K-step cannot undo.

    Parameters
    ----------
    corner : float
        ``a`` [rad/s], > 0.
    floor : float
        ``φ`` in (0, 1]; 1 gives the unit weight.

    Returns
    -------
    control.StateSpace
        First-order SISO weight, realisation ``(−φ a, (1 − φ) a, 1, 1)``.
    """
    a = require_range("corner", corner, 0.0, None, low_inclusive=False)
    floor = require_range("floor", floor, 0.0, 1.0, low_inclusive=False)
    return control.ss(-floor * a, (1.0 - floor) * a, 1.0, 1.0)


def _control_weight(gain: float, zero: float, pole: float, static_corner: float,
                    static_floor: float) -> control.StateSpace:
    """One channel of ``W_r``: the lead, times the static weight unless ``static_floor`` is 1."""
    lead = _lead(gain, zero, pole)
    if static_floor == 1.0:
        return lead
    return control.series(static_control_weight(static_corner, static_floor), lead)


def _lead(gain: float, zero: float, pole: float) -> control.StateSpace:
    """``gain (s/zero + 1)/(s/pole + 1)`` as a first-order state space."""
    # (s/z + 1)/(s/p + 1) = (p/z) + (1 − p/z) p/(s + p)
    # Split the residue between B and C so that the realisation stays balanced.
    d = pole / zero
    residue = gain * (1.0 - d) * pole
    b = math.sqrt(abs(residue))
    return control.ss(-pole, b, residue / b, gain * d)


def _second_order(num: tuple[float, float, float], den: tuple[float, float, float]) -> control.StateSpace:
    return control.ss(control.tf(list(num), list(den)))


def msi_weight(gain: float = 1.0) -> control.StateSpace:
    """``gain · s² · W_f(s)``: ISO 2631-1 motion-sickness weighted acceleration of a displacement.

    ``W_f`` is the ISO 2631-1:1997 frequency weighting for motion sickness (band
    limits 0.08–0.63 Hz, 2nd-order Butterworth each; a–v transition at 0.25 Hz,
    Q 0.86; upward step 0.0625/0.1 Hz, Q 0.8) — the band of O'Hanlon & McCauley's
    (1974) sickness incidence, which peaks near 0.17 Hz. Applied to a vertical
    displacement it gives the weighted vertical acceleration; relative degree 2
    (strictly proper), 8 states.

    Parameters
    ----------
    gain : float
        Overall gain (> 0).

    Returns
    -------
    control.StateSpace
        SISO weight, displacement [m] → weighted acceleration [gain · m/s²].
    """
    require_range("gain", gain, 0.0, None, low_inclusive=False)
    w = {k: 2.0 * math.pi * v for k, v in ISO_WF.items() if k.startswith("f")}
    high = _second_order((1.0, 0.0, 0.0), (1.0, math.sqrt(2.0) * w["f1"], w["f1"] ** 2))
    # s² times the low-pass band limit: biproper, so every section is proper.
    accel_low = _second_order((w["f2"] ** 2, 0.0, 0.0), (1.0, math.sqrt(2.0) * w["f2"], w["f2"] ** 2))
    transition = _second_order((0.0, 0.0, w["f4"] ** 2), (1.0, w["f4"] / ISO_WF["q4"], w["f4"] ** 2))
    step = _second_order((w["f6"] ** 2 / w["f5"] ** 2, w["f6"] ** 2 / (w["f5"] * ISO_WF["q5"]), w["f6"] ** 2),
                         (1.0, w["f6"] / ISO_WF["q6"], w["f6"] ** 2))
    return gain * control.series(high, accel_low, transition, step)


def objective_weight(objective: str, wp: control.StateSpace, band: DisturbanceBand, x_point: float | None,
                     performance_target: float) -> tuple[control.StateSpace, np.ndarray]:
    """Performance weight of a design objective and the motion combination it acts on.

    Parameters
    ----------
    objective : {"motions", "bow-msi", "blend"}
        ``motions``: ``wp`` on heave and pitch (the historical design); ``bow-msi``:
        :func:`msi_weight` on the vertical displacement ``ξ3 − x ξ5`` of the point at
        ``x_point``; ``blend``: both, three performance outputs (heave, pitch, MSI).
    wp : control.StateSpace
        The 2×2 motion weight (:func:`design_weights`).
    band : DisturbanceBand
        Sets the MSI weight's gain: at the mean band centre ω_c the wave-induced
        vertical acceleration at x, amplitude ``ω_c² √(a3² + (x a5)²)``, weighs
        ``1/performance_target``.
    x_point : float or None
        Longitudinal position [m], positive forward (required unless ``motions``).
    performance_target : float
        Residual fraction r aimed at (as for ``wp``).

    Returns
    -------
    (control.StateSpace, numpy.ndarray)
        The weight and ``S`` (k × 2) with weight input ``S [heave, pitch]``.
    """
    if objective not in OBJECTIVES:
        raise InputError("objective", f"must be one of {OBJECTIVES}, got {objective!r}")
    eye = np.eye(2)
    if objective == "motions":
        return wp, eye
    if x_point is None or not np.isfinite(x_point):
        raise InputError("x_point", f"a finite longitudinal position is needed for objective {objective!r}")
    w_c = float(np.mean(band.centre))
    a_x = math.hypot(band.amplitude[0], x_point * band.amplitude[1])
    unit = msi_weight(1.0)
    at_centre = abs(complex(np.squeeze(unit(1j * w_c))))
    msi = msi_weight(1.0 / (performance_target * a_x * at_centre))
    point = np.array([[1.0, -float(x_point)]])
    if objective == "blend":
        return control.append(wp, msi), np.vstack([eye, point])
    return msi, point
