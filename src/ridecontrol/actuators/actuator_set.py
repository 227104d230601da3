"""The ride-control actuator set at one speed: force/moment and driving energy of any angles.

Allocation variables are the three angles ``(fin, flap, tab)`` [rad]; the two T-foils
move together and so do the two tabs (symmetric heave/pitch). The set's heave force
and pitch moment (SPEC §2: ``M = −x·F`` for an upward force at x) are

    F = F_T + F_F,     M = −x_T·F_T − x_F·F_F

with ``F_T = n_T·½ρU²·A_T·C_LT(fin + τ·flap)`` and ``F_F = n_F·½ρU²·A_F·C_LF(tab)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..constants import RHO_SEAWATER, knots_to_ms
from ..errors import InputError, require_finite
from ..model.particulars import WPC86_ACTUATORS, WPC86_DESCRIPTION, WPC86_DESIGN_SPEED_KN, ActuatorLayout
from ..model.vessel_types import TFoilDescription, TrimTabDescription
from .energy import surface_energy
from .foils import TFoil, TrimTab, default_tfoil, default_trim_tab

__all__ = ["ANGLE_NAMES", "DEG", "LIMIT_TOLERANCE", "ActuatorLimits", "ActuatorSet", "actuator_geometry"]

DEG: float = math.pi / 180.0
ANGLE_NAMES: tuple[str, str, str] = ("fin", "flap", "tab")
LIMIT_TOLERANCE: float = 1e-12
"""Slack [rad] allowed on angle and rate limits for floating-point round-off."""


def actuator_geometry(layout: ActuatorLayout) -> tuple[TFoilDescription, TrimTabDescription]:
    """The T-foil and trim-tab descriptions of a layout (``wpc86``'s where the layout has none).

    Parameters
    ----------
    layout : ActuatorLayout
        Positions, counts and (from a vessel file) sizes and limits.

    Returns
    -------
    tuple of TFoilDescription, TrimTabDescription
        Sizes and limits at full scale.
    """
    return layout.tfoil or WPC86_DESCRIPTION.tfoil, layout.tab or WPC86_DESCRIPTION.tab


def _limits_of(tf: TFoilDescription, tb: TrimTabDescription) -> tuple[tuple[float, float, float], ...]:
    """(lower, upper, rate) of (fin, flap, tab) [rad, rad/s] from a vessel file's degrees."""
    lower = (tf.fin_angle_deg[0] * DEG, tf.flap_angle_deg[0] * DEG, tb.angle_deg[0] * DEG)
    upper = (tf.fin_angle_deg[1] * DEG, tf.flap_angle_deg[1] * DEG, tb.angle_deg[1] * DEG)
    return lower, upper, (tf.fin_rate_deg_s * DEG, tf.flap_rate_deg_s * DEG, tb.rate_deg_s * DEG)


@dataclass(frozen=True)
class ActuatorLimits:
    """Angle and rate limits of (fin, flap, tab).

    Parameters
    ----------
    lower, upper : tuple of 3 float
        Angle limits [rad]. Defaults (``data/wpc86.toml``): fin and flap ±15°, tab 0…15° (paper §3).
    rate : tuple of 3 float
        Rate limits [rad/s]. Default 13.5 °/s each (paper §3), full scale.
    """

    lower: tuple[float, float, float] = field(default_factory=lambda: _limits_of(WPC86_DESCRIPTION.tfoil, WPC86_DESCRIPTION.tab)[0])
    upper: tuple[float, float, float] = field(default_factory=lambda: _limits_of(WPC86_DESCRIPTION.tfoil, WPC86_DESCRIPTION.tab)[1])
    rate: tuple[float, float, float] = field(default_factory=lambda: _limits_of(WPC86_DESCRIPTION.tfoil, WPC86_DESCRIPTION.tab)[2])

    def __post_init__(self) -> None:
        for name in ("lower", "upper", "rate"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 3 or not all(math.isfinite(x) for x in v):
                raise InputError(f"limits.{name}", "needs three finite numbers (fin, flap, tab)")
            object.__setattr__(self, name, v)
        for i, n in enumerate(ANGLE_NAMES):
            if not self.lower[i] < self.upper[i]:
                raise InputError(f"limits.{n}", "lower angle limit must be below the upper one")
            if not self.rate[i] > 0.0:
                raise InputError(f"limits.rate.{n}", "rate limit must be > 0")
        if self.lower[2] < 0.0:
            raise InputError("limits.tab", "trim tabs only push the stern up: lower limit must be >= 0")

    def scaled(self, scale: float) -> "ActuatorLimits":
        """Limits at Froude scale 1:``scale``: angles unchanged, rates ×√λ.

        Parameters
        ----------
        scale : float
            Froude scale ratio λ (1 = full scale).

        Returns
        -------
        ActuatorLimits
            The scaled limits.
        """
        r = math.sqrt(scale)
        return ActuatorLimits(self.lower, self.upper, tuple(x * r for x in self.rate))

    def violation(self, previous, angles, dt: float) -> float | np.ndarray:
        """Largest violation of an angle or rate limit by the move ``previous → angles`` [rad].

        Zero when every angle is within its limits and every |Δα| ≤ rate·dt.

        Parameters
        ----------
        previous, angles : tuple of float or array_like, shape (..., 3)
            Fin, flap and tab angles before and after the move [rad] (arrays give
            an array result).
        dt : float
            Duration of the move [s].

        Returns
        -------
        float or ndarray
            The violation [rad].
        """
        a = np.asarray(angles, dtype=float)
        p = np.asarray(previous, dtype=float)
        lo = np.asarray(self.lower)
        hi = np.asarray(self.upper)
        step = np.asarray(self.rate) * dt
        v = np.maximum.reduce([lo - a, a - hi, np.abs(a - p) - step, np.zeros_like(a)])
        out = v.max(axis=-1)
        return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class ActuatorSet:
    """Two T-foils and two trim tabs at one ship speed.

    Parameters
    ----------
    tfoil : TFoil
        T-foil model (``count`` foils moving together).
    tab : TrimTab
        Trim-tab model (``count`` tabs moving together).
    speed : float
        Ship speed [m/s], > 0.
    limits : ActuatorLimits
        Angle and rate limits.
    rho : float
        Water density [kg/m³].
    scale : float
        Froude scale ratio λ of the data (1 = full scale); informational, used by
        the servo default time constant.
    """

    tfoil: TFoil
    tab: TrimTab
    speed: float
    limits: ActuatorLimits = field(default_factory=ActuatorLimits)
    rho: float = RHO_SEAWATER
    scale: float = 1.0
    # derived constants for the hot paths (scalar math)
    dynamic_pressure: float = field(init=False)
    tfoil_force_per_cl: float = field(init=False)
    tab_force_per_cl: float = field(init=False)
    tau: float = field(init=False)
    stiffness: tuple[float, float, float] = field(init=False)
    inertia: tuple[float, float, float] = field(init=False)
    friction: tuple[float, float, float] = field(init=False)
    force_scale: float = field(init=False)
    moment_scale: float = field(init=False)
    energy_scale: float = field(init=False)

    def __post_init__(self) -> None:
        speed = require_finite("speed", self.speed)
        if speed <= 0.0:
            raise InputError("speed", f"must be > 0 m/s (foils give no lift at rest), got {speed:g}")
        require_finite("rho", self.rho)
        if self.rho <= 0.0:
            raise InputError("rho", f"must be > 0, got {self.rho:g}")
        if self.tfoil.x == self.tab.x:
            raise InputError("tab.x", "T-foil and trim tab at the same x cannot set force and moment apart")
        set_ = object.__setattr__
        q = 0.5 * self.rho * speed * speed
        set_(self, "speed", speed)
        set_(self, "dynamic_pressure", q)
        set_(self, "tfoil_force_per_cl", self.tfoil.count * q * self.tfoil.area)
        set_(self, "tab_force_per_cl", self.tab.count * q * self.tab.area)
        set_(self, "tau", self.tfoil.flap_effectiveness)
        tf, tb = self.tfoil, self.tab
        set_(self, "stiffness", (tf.count * tf.fin_drive.stiffness(tf.area, speed, self.rho),
                                 tf.count * tf.flap_drive.stiffness(tf.flap_area, speed, self.rho),
                                 tb.count * tb.drive.stiffness(tb.area, speed, self.rho)))
        set_(self, "inertia", (tf.count * tf.fin_drive.inertia, tf.count * tf.flap_drive.inertia,
                               tb.count * tb.drive.inertia))
        set_(self, "friction", (tf.fin_drive.friction_fraction, tf.flap_drive.friction_fraction,
                                tb.drive.friction_fraction))
        self._check_tables_cover_limits()
        lo_t, hi_t = self.tfoil.lift.range_on(*self.effective_angle_range)
        lo_f, hi_f = self.tab.lift.value(self.limits.lower[2]), self.tab.lift.value(self.limits.upper[2])
        corners = [(self.tfoil_force_per_cl * ct, self.tab_force_per_cl * cf)
                   for ct in (lo_t, hi_t) for cf in (lo_f, hi_f)]
        set_(self, "force_scale", max(abs(p + s) for p, s in corners))
        set_(self, "moment_scale", max(abs(-tf.x * p - tb.x * s) for p, s in corners))
        set_(self, "energy_scale", sum(0.5 * (1 + f) * k * max(abs(lo), abs(hi)) ** 2 for f, k, lo, hi in
                                       zip(self.friction, self.stiffness, self.limits.lower, self.limits.upper)))

    def _check_tables_cover_limits(self) -> None:
        e_lo, e_hi = self.effective_angle_range
        a0, a1 = self.tfoil.lift.angle_range
        if e_lo < a0 or e_hi > a1:
            raise InputError("tfoil.lift", f"table covers {a0 / DEG:.3g}…{a1 / DEG:.3g} deg but the fin/flap limits "
                                           f"reach effective angles {e_lo / DEG:.3g}…{e_hi / DEG:.3g} deg")
        t0, t1 = self.tab.lift.angle_range
        if self.limits.lower[2] < t0 or self.limits.upper[2] > t1:
            raise InputError("tab.lift", f"table covers {t0 / DEG:.3g}…{t1 / DEG:.3g} deg but the tab limits are "
                                         f"{self.limits.lower[2] / DEG:.3g}…{self.limits.upper[2] / DEG:.3g} deg")

    # ------------------------------------------------------------ construction
    @classmethod
    def default(cls, speed: float | None = None, *, scale: float = 1.0,
                layout: ActuatorLayout = WPC86_ACTUATORS, rho: float = RHO_SEAWATER) -> "ActuatorSet":
        """A vessel's actuators at a speed: the layout's T-foils and tabs (default: ``wpc86``'s).

        Parameters
        ----------
        speed : float, optional
            Ship speed [m/s] at the chosen scale; default: the design speed
            41 kn (21.09 m/s full scale) Froude-scaled to ``scale``.
        scale : float
            Froude scale ratio λ (1 = full scale, 22 = the paper's tank model).
        layout : ActuatorLayout
            Full-scale actuator positions and counts (default ``WPC86_ACTUATORS``); its
            ``tfoil`` and ``tab`` (from a vessel file) give sizes and limits, else ``wpc86``'s.
        rho : float
            Water density [kg/m³].
        """
        if speed is None:
            speed = knots_to_ms(WPC86_DESIGN_SPEED_KN) / math.sqrt(scale)
        tf, tb = actuator_geometry(layout)
        lower, upper, rate = _limits_of(tf, tb)
        return cls(tfoil=default_tfoil(layout.tfoil_x, scale=scale, count=layout.n_tfoils, geometry=tf),
                   tab=default_trim_tab(layout.tab_x, scale=scale, count=layout.n_tabs, geometry=tb),
                   speed=speed, limits=ActuatorLimits(lower, upper, rate).scaled(scale), rho=rho, scale=scale)

    def at_speed(self, speed: float) -> "ActuatorSet":
        """The same actuators at another speed.

        Parameters
        ----------
        speed : float
            Ship speed [m/s] at the set's scale.

        Returns
        -------
        ActuatorSet
            A copy at ``speed``.
        """
        return ActuatorSet(self.tfoil, self.tab, speed, self.limits, self.rho, self.scale)

    # ------------------------------------------------------------ geometry
    @property
    def effective_angle_range(self) -> tuple[float, float]:
        """Range of α_e = fin + τ·flap allowed by the angle limits [rad]."""
        lo, hi = self.limits.lower, self.limits.upper
        return lo[0] + self.tau * lo[1], hi[0] + self.tau * hi[1]

    # ------------------------------------------------------------ forces
    def lifts(self, angles):
        """Total T-foil lift and total tab lift ``(F_T, F_F)`` [N] for angles (fin, flap, tab).

        Parameters
        ----------
        angles : tuple of float or array_like, shape (..., 3)
            Fin, flap and tab angles [rad]: one triple (returns a tuple of floats)
            or an array (returns an array of shape (..., 2)).

        Returns
        -------
        tuple of float or ndarray
            ``(F_T, F_F)`` [N].
        """
        if isinstance(angles, (tuple, list)) and len(angles) == 3 and not hasattr(angles[0], "__len__"):
            fin, flap, tab = angles
            return (self.tfoil_force_per_cl * self.tfoil.lift.value(fin + self.tau * flap),
                    self.tab_force_per_cl * self.tab.lift.value(tab))
        a = np.asarray(angles, dtype=float)
        if a.shape[-1:] != (3,):
            raise InputError("angles", f"expected (fin, flap, tab) in the last axis, got shape {a.shape}")
        ft = self.tfoil_force_per_cl * self.tfoil.lift.values(a[..., 0] + self.tau * a[..., 1])
        ff = self.tab_force_per_cl * self.tab.lift.values(a[..., 2])
        return np.stack([ft, ff], axis=-1)

    def force_moment(self, angles):
        """Heave force F [N] and pitch moment M [N m] produced by angles (fin, flap, tab) [rad].

        Parameters
        ----------
        angles : tuple of 3 float or array_like of shape (..., 3)
            Fin, flap and tab angles [rad].

        Returns
        -------
        tuple of float or ndarray of shape (..., 2)
            ``(F, M)`` with ``F = F_T + F_F`` and ``M = −x_T·F_T − x_F·F_F``.
        """
        xt, xf = self.tfoil.x, self.tab.x
        lifts = self.lifts(angles)
        if isinstance(lifts, tuple):
            ft, ff = lifts
            return ft + ff, -xt * ft - xf * ff
        return np.stack([lifts[..., 0] + lifts[..., 1], -xt * lifts[..., 0] - xf * lifts[..., 1]], axis=-1)

    def lifts_for(self, demand: tuple[float, float]) -> tuple[float, float]:
        """The unique (F_T, F_F) that produce ``demand = (F, M)`` (inverse of the 2×2 lift map).

        Parameters
        ----------
        demand : tuple of float
            Heave force F [N] and pitch moment M [N m].

        Returns
        -------
        tuple of float
            Total T-foil lift F_T and total tab lift F_F [N].
        """
        f, m = demand
        xt, xf = self.tfoil.x, self.tab.x
        ft = (-m - xf * f) / (xt - xf)
        return ft, f - ft

    # ------------------------------------------------------------ energy
    def driving_energy(self, previous, angles, dt: float):
        """Servo driving energy ΔJ [J] of the move ``previous → angles`` over ``dt`` (paper eq. 10–21).

        Parameters
        ----------
        previous, angles : tuple of 3 float or array_like of shape (..., 3)
            Angles (fin, flap, tab) at steps k and k+1 [rad].
        dt : float
            Step Δt [s], > 0.

        Returns
        -------
        float or ndarray
            Sum over fin, flap and tab of both units of each (see
            :func:`~ridecontrol.actuators.energy.surface_energy`).
        """
        if not dt > 0.0:
            raise InputError("dt", f"must be > 0 s, got {dt!r}")
        k, j, f = self.stiffness, self.inertia, self.friction
        if isinstance(angles, (tuple, list)) and isinstance(previous, (tuple, list)) \
                and not hasattr(angles[0], "__len__"):
            return sum(surface_energy(k[i], j[i], f[i], previous[i], angles[i], dt) for i in range(3))
        a = np.asarray(angles, dtype=float)
        p = np.asarray(previous, dtype=float)
        return sum(surface_energy(k[i], j[i], f[i], p[..., i], a[..., i], dt) for i in range(3))

    # ------------------------------------------------------------ limits
    def feasible_intervals(self, previous: tuple[float, float, float], dt: float
                           ) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
        """Angle intervals reachable in one step: angle limits ∩ rate limits [rad].

        Parameters
        ----------
        previous : tuple of float
            Fin, flap and tab angles at the start of the step [rad].
        dt : float
            Step length [s].

        Returns
        -------
        tuple of (float, float)
            ``(low, high)`` of fin, flap and tab [rad].
        """
        lo, hi, r = self.limits.lower, self.limits.upper, self.limits.rate
        out = []
        for i in range(3):
            a = previous[i]
            step = r[i] * dt
            out.append((max(lo[i], a - step), min(hi[i], a + step)))
        return out[0], out[1], out[2]

    def force_moment_of(self, fin: float, flap: float, tab: float) -> tuple[float, float]:
        """Scalar fast path of :meth:`force_moment` for one (fin, flap, tab).

        Parameters
        ----------
        fin, flap, tab : float
            Angles [rad].

        Returns
        -------
        tuple of float
            Heave force [N] and pitch moment [N m].
        """
        ft = self.tfoil_force_per_cl * self.tfoil.lift.value(fin + self.tau * flap)
        ff = self.tab_force_per_cl * self.tab.lift.value(tab)
        return ft + ff, -self.tfoil.x * ft - self.tab.x * ff

    def energy_of(self, previous: tuple[float, float, float], fin: float, flap: float, tab: float,
                  dt: float) -> float:
        """Scalar fast path of :meth:`driving_energy` for one move (``dt`` > 0 assumed).

        Parameters
        ----------
        previous : tuple of float
            Fin, flap and tab angles before the move [rad].
        fin, flap, tab : float
            Angles after the move [rad].
        dt : float
            Duration of the move [s].

        Returns
        -------
        float
            Driving energy ΔJ [J].
        """
        k, j, f = self.stiffness, self.inertia, self.friction
        inv = 1.0 / (dt * dt)
        a0, a1, a2 = previous
        d0, d1, d2 = fin - a0, flap - a1, tab - a2
        return ((1.0 + f[0]) * (0.5 * k[0] * (fin * fin - a0 * a0) + j[0] * d0 * d0 * inv)
                + (1.0 + f[1]) * (0.5 * k[1] * (flap * flap - a1 * a1) + j[1] * d1 * d1 * inv)
                + (1.0 + f[2]) * (0.5 * k[2] * (tab * tab - a2 * a2) + j[2] * d2 * d2 * inv))

    def validate_request(self, demand, previous, dt) -> tuple[float, float, tuple[float, float, float], float]:
        """Check an allocation request and return it as floats.

        Parameters
        ----------
        demand : tuple of float
            Demanded heave force [N] and pitch moment [N m].
        previous : tuple of float
            Fin, flap and tab angles of the previous step [rad].
        dt : float
            Step length [s].

        Returns
        -------
        tuple
            ``(F, M, previous, dt)`` as floats.

        Raises
        ------
        InputError
            NaN/inf demand, ``dt`` not > 0, previous angles not finite or outside
            the angle limits.
        """
        try:
            f, m = demand
            f, m = float(f), float(m)
        except (TypeError, ValueError):
            raise InputError("demand", "expected two numbers (F_u [N], M_u [N m])") from None
        if not (math.isfinite(f) and math.isfinite(m)):
            raise InputError("demand", f"F_u and M_u must be finite numbers, got ({f!r}, {m!r})")
        try:
            dt = float(dt)
        except (TypeError, ValueError):
            raise InputError("dt", f"must be a number of seconds > 0, got {dt!r}") from None
        if not (dt > 0.0 and math.isfinite(dt)):
            raise InputError("dt", f"must be a finite number of seconds > 0, got {dt!r}")
        try:
            a0, a1, a2 = previous
            a0, a1, a2 = float(a0), float(a1), float(a2)
        except (TypeError, ValueError):
            raise InputError("previous", "expected three angles (fin, flap, tab) [rad]") from None
        lo, hi = self.limits.lower, self.limits.upper
        tol = LIMIT_TOLERANCE
        if not (lo[0] - tol <= a0 <= hi[0] + tol and lo[1] - tol <= a1 <= hi[1] + tol
                and lo[2] - tol <= a2 <= hi[2] + tol):
            for i, (name, x) in enumerate(zip(ANGLE_NAMES, (a0, a1, a2))):
                if not (lo[i] - tol <= x <= hi[i] + tol):  # also catches NaN
                    raise InputError(f"previous.{name}", f"{x / DEG:.6g} deg is outside the allowed range "
                                                         f"[{lo[i] / DEG:g}, {hi[i] / DEG:g}] deg")
        return f, m, (min(max(a0, lo[0]), hi[0]), min(max(a1, lo[1]), hi[1]), min(max(a2, lo[2]), hi[2])), dt

    def weighted_residual(self, demand, achieved) -> float:
        """Residual norm ``sqrt((ΔF/F_s)² + (ΔM/M_s)²)`` with the set's force and moment scales.

        Parameters
        ----------
        demand, achieved : tuple of float
            Demanded and achieved heave force [N] and pitch moment [N m].

        Returns
        -------
        float
            The dimensionless residual.
        """
        return math.hypot((achieved[0] - demand[0]) / self.force_scale,
                          (achieved[1] - demand[1]) / self.moment_scale)
