"""Lift-coefficient curves as data tables, and the default curves.

A :class:`LiftCurve` is a table ``C_L(angle)`` interpolated linearly between its
knots. Tables are the data; formulas only build the defaults:

* T-foil (:func:`tfoil_lift_curve`): NACA 2412 section data (2-D lift slope
  0.105 /deg, zero-lift angle −2.2°, c_l,max ≈ 1.6, c_l,min ≈ −1.2 from
  Abbott & von Doenhoff, *Theory of Wing Sections*, 1959, App. IV, Re ≈ 6·10⁶),
  corrected to the foil's aspect ratio with the Whicker–Fehlner (1958) low-aspect-
  ratio formula plus its cross-flow term, with a 3-D maximum lift of 0.9 × the
  section value, and a gentle post-stall fall to 70 % of the maximum lift.
  The argument is the *effective* angle ``α_e = α_fin + τ·α_flap`` (flap
  effectiveness τ from thin-aerofoil theory, :func:`thin_aerofoil_flap_effectiveness`).
* Trim tab (:func:`trim_tab_lift_curve`): Savitsky & Brown (1976),
  ΔL = 0.046 · δ[deg] · σ · L_f · b · ½ρU², i.e. ``C_L = 0.046·δ[deg]`` on the tab
  area ``σ·b·L_f``, for 0 ≤ δ ≤ 15°.

Shape rule (checked on construction, "monotone where it must be"): the table is
strictly increasing from its minimum to its maximum (the attached-flow branch);
outside that range (post-stall) it must be strictly decreasing. A trim-tab table
must be strictly increasing over its whole range. Users load measured curves with
:meth:`LiftCurve.from_csv`.
"""

from __future__ import annotations

import bisect
import csv
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..io import write_text

__all__ = ["NACA2412_CL_MAX", "NACA2412_CL_MIN", "NACA2412_SLOPE_PER_DEG", "NACA2412_ZERO_LIFT_DEG",
           "SAVITSKY_BROWN_PER_DEG", "LiftCurve", "tfoil_lift_curve", "thin_aerofoil_flap_effectiveness",
           "tfoil_lift_slope", "trim_tab_lift_curve", "whicker_fehlner_slope"]

NACA2412_SLOPE_PER_DEG: float = 0.105
"""2-D lift-curve slope of NACA 2412 [1/deg] (SPEC §5; Abbott & von Doenhoff 1959)."""

NACA2412_ZERO_LIFT_DEG: float = -2.2
"""Zero-lift angle of NACA 2412 [deg] (SPEC §5; Abbott & von Doenhoff 1959)."""

NACA2412_CL_MAX: float = 1.6
"""Approximate 2-D maximum lift coefficient of NACA 2412 at Re ≈ 6e6 (Abbott & von Doenhoff 1959)."""

NACA2412_CL_MIN: float = -1.2
"""Approximate 2-D minimum (negative-stall) lift coefficient of NACA 2412 at Re ≈ 6e6."""

SAVITSKY_BROWN_PER_DEG: float = 0.046
"""Trim-tab lift coefficient per degree on the tab area (Savitsky & Brown 1976)."""


@dataclass(frozen=True)
class _Branch:
    """One strictly monotone run of a table, prepared for inversion by bisection."""

    start: int
    stop: int  # inclusive knot index
    increasing: bool
    keys: tuple[float, ...]  # values (increasing) or negated values (decreasing)
    vmin: float
    vmax: float


@dataclass(frozen=True)
class LiftCurve:
    """A lift-coefficient table ``C_L(angle)`` with linear interpolation (a shipped CSV curve).

    Parameters
    ----------
    angles : sequence of float
        Knot angles [rad], strictly increasing, at least two.
    coefficients : sequence of float
        Lift coefficient at each knot [-].
    name : str
        Label used in messages and files.
    monotone : bool
        If True the whole table must be strictly increasing (trim tabs). If False
        it must be strictly increasing between its minimum and maximum and strictly
        decreasing outside (post-stall).

    Notes
    -----
    Outside the knot range the curve is held at its end values; the actuator
    angle limits always lie inside the table (checked by the actuator models).
    """

    angles: tuple[float, ...]
    coefficients: tuple[float, ...]
    name: str = "lift curve"
    monotone: bool = False
    branches: tuple[_Branch, ...] = field(init=False, repr=False, compare=False)
    extremum_angles: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        a = tuple(float(v) for v in self.angles)
        c = tuple(float(v) for v in self.coefficients)
        object.__setattr__(self, "angles", a)
        object.__setattr__(self, "coefficients", c)
        field_name = f"{self.name}.angles"
        if len(a) != len(c):
            raise InputError(self.name, f"{len(a)} angles but {len(c)} coefficients")
        if len(a) < 2:
            raise InputError(field_name, "a lift table needs at least two knots")
        if not all(math.isfinite(v) for v in a + c):
            raise InputError(self.name, "angles and coefficients must be finite numbers")
        if any(a[i + 1] <= a[i] for i in range(len(a) - 1)):
            raise InputError(field_name, "knot angles must be strictly increasing")
        branches = _monotone_branches(c)
        self._check_shape(branches, c)
        object.__setattr__(self, "branches", tuple(
            _Branch(s, e, inc, tuple(c[s:e + 1]) if inc else tuple(-v for v in c[s:e + 1]),
                    min(c[s], c[e]), max(c[s], c[e]))
            for s, e, inc in branches))
        interior = sorted({a[s] for s, _, _ in branches[1:]})
        object.__setattr__(self, "extremum_angles", tuple(interior))

    def _check_shape(self, branches: list[tuple[int, int, bool]], c: tuple[float, ...]) -> None:
        """Enforce the attached-flow monotonicity rule (see module docstring)."""
        field_name = f"{self.name}.coefficients"
        if any(c[i + 1] == c[i] for i in range(len(c) - 1)):
            raise InputError(field_name, "lift table has a flat segment; C_L must be strictly monotone "
                                         "so that each lift has isolated angles")
        pattern = tuple(inc for _, _, inc in branches)
        if self.monotone:
            if pattern != (True,):
                raise InputError(field_name, "this lift table must be strictly increasing over its whole "
                                             "angle range")
        elif pattern not in ((True,), (False, True), (True, False), (False, True, False)):
            raise InputError(field_name, "lift table must increase strictly from its minimum to its maximum "
                                         "(attached flow) and may only decrease beyond them (post-stall)")

    # ------------------------------------------------------------------ values
    @property
    def angle_range(self) -> tuple[float, float]:
        """First and last knot angle [rad]."""
        return self.angles[0], self.angles[-1]

    def value(self, angle: float) -> float:
        """Lift coefficient at one angle (scalar, no numpy overhead).

        Parameters
        ----------
        angle : float
            Angle [rad]; beyond the table the end value holds.

        Returns
        -------
        float
            C_L.
        """
        a, c = self.angles, self.coefficients
        if angle <= a[0]:
            return c[0]
        if angle >= a[-1]:
            return c[-1]
        i = bisect.bisect_right(a, angle) - 1
        t = (angle - a[i]) / (a[i + 1] - a[i])
        return c[i] + t * (c[i + 1] - c[i])

    def values(self, angles: np.ndarray) -> np.ndarray:
        """Lift coefficients at an array of angles (vectorised).

        Parameters
        ----------
        angles : array_like
            Angles [rad].

        Returns
        -------
        ndarray
            C_L at each angle.
        """
        return np.interp(angles, self.angles, self.coefficients)

    def slope(self, angle: float) -> float:
        """dC_L/dangle of the table segment containing ``angle``.

        Parameters
        ----------
        angle : float
            Angle [rad] in the segment; beyond the table, the end segment's slope.

        Returns
        -------
        float
            The slope [1/rad].
        """
        a, c = self.angles, self.coefficients
        i = min(max(bisect.bisect_right(a, angle) - 1, 0), len(a) - 2)
        return (c[i + 1] - c[i]) / (a[i + 1] - a[i])

    def range_on(self, low: float, high: float) -> tuple[float, float]:
        """Minimum and maximum of ``C_L`` over the angle interval ``[low, high]``.

        Parameters
        ----------
        low, high : float
            Ends of the interval [rad].

        Returns
        -------
        tuple of float
            ``(min, max)`` of C_L.
        """
        v0, v1 = self.value(low), self.value(high)
        lo, hi = (v0, v1) if v0 <= v1 else (v1, v0)
        for x in self.extremum_angles:
            if low < x < high:
                v = self.value(x)
                lo = v if v < lo else lo
                hi = v if v > hi else hi
        return lo, hi

    def inverse_on(self, target: float, low: float, high: float) -> list[float]:
        """All angles in ``[low, high]`` with ``C_L(angle) = target``, one per monotone branch.

        Parameters
        ----------
        target : float
            Lift coefficient to reach.
        low, high : float
            Angle interval [rad].

        Returns
        -------
        list of float
            Solutions, at most one per monotone branch. ``target`` values within
            1e-12 of the branch's range on the interval are accepted and clamped.
        """
        a = self.angles
        out: list[float] = []
        tol = 1e-12 * (1.0 + abs(target))
        for br in self.branches:
            if target < br.vmin - tol or target > br.vmax + tol:
                continue
            lo = max(low, a[br.start])
            hi = min(high, a[br.stop])
            if lo > hi:
                continue
            v_lo, v_hi = self.value(lo), self.value(hi)
            vmin, vmax = (v_lo, v_hi) if br.increasing else (v_hi, v_lo)
            if target < vmin - tol or target > vmax + tol:
                continue
            key = target if br.increasing else -target
            j = bisect.bisect_left(br.keys, key) - 1
            j = min(max(j, 0), len(br.keys) - 2)
            k0, k1 = br.keys[j], br.keys[j + 1]
            x0, x1 = a[br.start + j], a[br.start + j + 1]
            x = x0 + (key - k0) * (x1 - x0) / (k1 - k0)
            out.append(min(max(x, lo), hi))
        return out

    # ------------------------------------------------------------------ files
    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], *, monotone: bool = False,
                 name: str | None = None) -> "LiftCurve":
        """Load a measured curve from a CSV file with columns ``angle_deg,cl``.

        Parameters
        ----------
        path : path-like
            CSV file; a header row naming ``angle_deg`` and ``cl`` is required.
        monotone : bool
            Require strict increase over the whole table (trim tabs).
        name : str, optional
            Label; defaults to the file name.

        Returns
        -------
        LiftCurve
        """
        p = Path(path)
        label = name or p.name
        try:
            with p.open(newline="") as fh:
                rows = list(csv.DictReader(fh))
        except OSError as exc:
            raise InputError(str(p), f"cannot read lift table: {exc}") from exc
        if not rows or "angle_deg" not in rows[0] or "cl" not in rows[0]:
            raise InputError(str(p), "lift table needs a header with columns 'angle_deg' and 'cl'")
        try:
            ang = [math.radians(float(r["angle_deg"])) for r in rows]
            cl = [float(r["cl"]) for r in rows]
        except (TypeError, ValueError) as exc:
            raise InputError(str(p), f"non-numeric entry in lift table: {exc}") from exc
        return cls(tuple(ang), tuple(cl), name=label, monotone=monotone)

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the table as CSV (``angle_deg,cl``), atomically; return ``path`` as a :class:`~pathlib.Path`.

        Parameters
        ----------
        path : path-like
            CSV file to write (read back with :meth:`from_csv`).
        """
        lines = ["angle_deg,cl"]
        lines += [f"{math.degrees(x):.10g},{c:.10g}" for x, c in zip(self.angles, self.coefficients)]
        return write_text("\n".join(lines) + "\n", path)


def _monotone_branches(c: tuple[float, ...]) -> list[tuple[int, int, bool]]:
    """Split a sequence into maximal strictly monotone runs (start, stop, increasing)."""
    runs: list[tuple[int, int, bool]] = []
    start = 0
    inc = c[1] > c[0]
    for i in range(1, len(c) - 1):
        now_inc = c[i + 1] > c[i]
        if now_inc != inc:
            runs.append((start, i, inc))
            start, inc = i, now_inc
    runs.append((start, len(c) - 1, inc))
    return runs


# ---------------------------------------------------------------------- formulas
def whicker_fehlner_slope(section_slope: float, aspect_ratio: float, sweep: float = 0.0) -> float:
    """Lift-curve slope of a low-aspect-ratio control surface [1/rad].

    Whicker & Fehlner (1958), DTMB Report 933, with the section slope ``a0`` in
    place of their 0.9·2π: ``a = a0·A / (1.8 + cosΛ·sqrt(A²/cos⁴Λ + 4))``.
    It tends to ``a0`` for A → ∞.

    Parameters
    ----------
    section_slope : float
        2-D lift slope a0 [1/rad].
    aspect_ratio : float
        Effective aspect ratio span²/area [-].
    sweep : float
        Quarter-chord sweep angle Λ [rad].
    """
    if aspect_ratio <= 0:
        raise InputError("aspect_ratio", f"must be > 0, got {aspect_ratio}")
    c = math.cos(sweep)
    return section_slope * aspect_ratio / (1.8 + c * math.sqrt(aspect_ratio**2 / c**4 + 4.0))


def thin_aerofoil_flap_effectiveness(flap_chord_ratio: float) -> float:
    """Plain-flap effectiveness τ = dα_e/dδ from thin-aerofoil theory.

    ``τ = 1 − (θ_f − sin θ_f)/π`` with ``cos θ_f = 2E − 1`` and ``E = c_f/c``
    (e.g. Abbott & von Doenhoff 1959, §8; Anderson, *Fundamentals of
    Aerodynamics*, §4.11). τ(0.25) ≈ 0.609, τ(1) = 1.

    Parameters
    ----------
    flap_chord_ratio : float
        Flap chord over total chord, in (0, 1].
    """
    if not 0.0 < flap_chord_ratio <= 1.0:
        raise InputError("flap_chord_ratio", f"must be in (0, 1], got {flap_chord_ratio}")
    theta = math.acos(2.0 * flap_chord_ratio - 1.0)
    return 1.0 - (theta - math.sin(theta)) / math.pi


def tfoil_lift_curve(aspect_ratio: float, *, section_slope_per_deg: float = NACA2412_SLOPE_PER_DEG,
                     zero_lift_deg: float = NACA2412_ZERO_LIFT_DEG, cl_max_2d: float = NACA2412_CL_MAX,
                     cl_min_2d: float = NACA2412_CL_MIN, sweep: float = 0.0, crossflow_cd: float = 0.8,
                     span_efficiency_cl_max: float = 0.9, post_stall_fraction: float = 0.7,
                     post_stall_decay_deg: float = 3.0, half_range_deg: float = 40.0,
                     step_deg: float = 0.25) -> LiftCurve:
    """Default T-foil lift table ``C_L(α_e)`` from section data with finite-span correction.

    Attached flow: ``C_L = a·(α_e − α0) + (C_Dc/A)·(α_e − α0)·|α_e − α0|`` (Whicker–
    Fehlner slope ``a`` and cross-flow term with square-tip C_Dc ≈ 0.8), capped at
    ``C_L,max = 0.9·c_l,max`` (and the negative counterpart). Past the stall angle the
    lift decays exponentially to ``post_stall_fraction`` of the peak.

    Parameters
    ----------
    aspect_ratio : float
        span²/area of the foil [-].
    section_slope_per_deg, zero_lift_deg, cl_max_2d, cl_min_2d : float
        Section data (defaults NACA 2412).
    sweep : float
        Quarter-chord sweep [rad].
    crossflow_cd : float
        Cross-flow drag coefficient of the nonlinear lift term [-].
    span_efficiency_cl_max : float
        Ratio of 3-D to 2-D maximum lift [-].
    post_stall_fraction, post_stall_decay_deg : float
        Post-stall asymptote (fraction of peak) and decay angle [deg].
    half_range_deg, step_deg : float
        Table extent ±[deg] and spacing [deg].

    Returns
    -------
    LiftCurve
        Table over the effective angle [rad].
    """
    a = whicker_fehlner_slope(math.degrees(section_slope_per_deg), aspect_ratio, sweep)
    k = crossflow_cd / aspect_ratio
    a0 = math.radians(zero_lift_deg)
    peak_pos = span_efficiency_cl_max * cl_max_2d
    peak_neg = span_efficiency_cl_max * cl_min_2d

    def attached(alpha: float) -> float:
        r = alpha - a0
        return a * r + k * r * abs(r)

    def stall_angle(peak: float) -> float:
        # attached(α) is monotone, so bisection finds where it reaches the peak
        lo, hi = a0, a0 + math.copysign(math.radians(89.0), peak)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if (attached(mid) - peak) * math.copysign(1.0, peak) < 0:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    s_pos, s_neg = stall_angle(peak_pos), stall_angle(peak_neg)
    decay = math.radians(post_stall_decay_deg)

    def cl(alpha: float) -> float:
        if alpha > s_pos:
            return peak_pos * (post_stall_fraction + (1 - post_stall_fraction) * math.exp(-(alpha - s_pos) / decay))
        if alpha < s_neg:
            return peak_neg * (post_stall_fraction + (1 - post_stall_fraction) * math.exp((alpha - s_neg) / decay))
        return attached(alpha)

    n = int(round(2 * half_range_deg / step_deg))
    grid = sorted({math.radians(-half_range_deg + i * step_deg) for i in range(n + 1)} | {s_pos, s_neg})
    return LiftCurve(tuple(grid), tuple(cl(x) for x in grid), name="tfoil_lift", monotone=False)


def tfoil_lift_slope(aspect_ratio: float) -> float:
    """Lift slope of the default T-foil curve at zero effective angle [1/rad]: the fin slope the simulator uses.

    The slope of :func:`tfoil_lift_curve`'s table segment at ``α_e = 0`` (the
    Whicker–Fehlner slope plus the cross-flow term at the zero-lift offset), the
    value the allocation and the foil damping read from the actuators, so that the
    μ design's actuator authority (:func:`ridecontrol.design.weights.actuator_authority`)
    sees the same lift law as the simulation.

    Parameters
    ----------
    aspect_ratio : float
        span²/area of the foil [-], > 0.

    Returns
    -------
    float
        dC_L/dα_e at α_e = 0 [1/rad] (3.033 for wpc86's fin, AR 2.50).
    """
    return tfoil_lift_curve(aspect_ratio).slope(0.0)


def trim_tab_lift_curve(max_deg: float = 15.0, *, per_deg: float = SAVITSKY_BROWN_PER_DEG,
                        step_deg: float = 0.5) -> LiftCurve:
    """Default trim-tab lift table ``C_L(δ)`` on the tab area (Savitsky & Brown 1976).

    Parameters
    ----------
    max_deg : float
        Largest tabulated deflection [deg] (the tab range is 0…15°).
    per_deg : float
        Lift coefficient per degree [1/deg].
    step_deg : float
        Knot spacing [deg].

    Returns
    -------
    LiftCurve
        Strictly increasing table over 0…max_deg [rad].
    """
    n = int(round(max_deg / step_deg))
    deg = [i * step_deg for i in range(n + 1)]
    return LiftCurve(tuple(math.radians(d) for d in deg), tuple(per_deg * d for d in deg),
                     name="trim_tab_lift", monotone=True)
