"""T-foil (fin + flap) and trim-tab models: geometry, lift (paper eq. 3) and drive constants.

Lift of one T-foil ``F = ½ρU²·A_T·C_LT(α_fin + τ·α_flap)`` and of one trim tab
``F = ½ρU²·A_F·C_LF(α_tab)``. ``A_T`` is the whole planform (fin + flap, the paper's
``A_T + A_TF``). Both surfaces of a kind move together (symmetric heave/pitch), so
the set's force is ``count`` times one surface's.

Default geometry: ``[tfoil]`` and ``[trim_tab]`` of ``data/wpc86.toml`` (SPEC §5, paper
Tables 2–3: T-foil 8.8 m², span 4.690 m, chords 2.345/1.407 m, NACA 2412; trim tab
4.8 m × 1.1 m; chosen: flap chord 25 % of the foil chord). Chosen here and
documented in ``docs/actuators.md``: the drive constants of :class:`~ridecontrol.actuators.energy.HingeMomentModel`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import InputError
from ..model.particulars import WPC86_DESCRIPTION
from ..model.vessel_types import TFoilDescription, TrimTabDescription
from .energy import HingeMomentModel
from .lift import (LiftCurve, SAVITSKY_BROWN_PER_DEG, thin_aerofoil_flap_effectiveness, tfoil_lift_curve,
                   trim_tab_lift_curve, whicker_fehlner_slope, NACA2412_SLOPE_PER_DEG)

__all__ = ["TFoil", "TrimTab", "default_tfoil", "default_trim_tab"]

def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise InputError(name, f"must be a finite number > 0, got {value!r}")


@dataclass(frozen=True)
class TFoil:
    """A T-foil with fin and trailing-edge flap.

    Parameters
    ----------
    area : float
        Planform area of one foil including the flap [m²].
    span : float
        Span of one foil [m].
    flap_chord_ratio : float
        Flap chord / foil chord [-].
    lift : LiftCurve
        ``C_L`` of the foil versus the effective angle ``α_fin + τ·α_flap`` [rad].
    fin_drive, flap_drive : HingeMomentModel
        Servo moment constants of the fin (on ``area``) and the flap (on the flap area).
    x : float
        Longitudinal position of the centre of lift [m] (body axes, forward +).
    count : int
        Number of foils moving together.
    flap_effectiveness : float, optional
        τ; default from thin-aerofoil theory for ``flap_chord_ratio``.
    """

    area: float
    span: float
    flap_chord_ratio: float
    lift: LiftCurve
    fin_drive: HingeMomentModel
    flap_drive: HingeMomentModel
    x: float
    count: int = 2
    flap_effectiveness: float = field(default=float("nan"))

    def __post_init__(self) -> None:
        _positive("tfoil.area", self.area)
        _positive("tfoil.span", self.span)
        if not 0.0 < self.flap_chord_ratio <= 1.0:
            raise InputError("tfoil.flap_chord_ratio", f"must be in (0, 1], got {self.flap_chord_ratio}")
        if self.count < 1:
            raise InputError("tfoil.count", f"must be >= 1, got {self.count}")
        if math.isnan(self.flap_effectiveness):
            object.__setattr__(self, "flap_effectiveness",
                               thin_aerofoil_flap_effectiveness(self.flap_chord_ratio))
        _positive("tfoil.flap_effectiveness", self.flap_effectiveness)

    @property
    def aspect_ratio(self) -> float:
        """span²/area [-]."""
        return self.span**2 / self.area

    @property
    def mean_chord(self) -> float:
        """area/span [m]."""
        return self.area / self.span

    @property
    def flap_area(self) -> float:
        """Flap planform area [m²]."""
        return self.flap_chord_ratio * self.area

    @property
    def flap_chord(self) -> float:
        """Mean flap chord [m]."""
        return self.flap_chord_ratio * self.mean_chord

    def effective_angle(self, fin: float, flap: float) -> float:
        """The effective angle of attack α_e = α_fin + τ·α_flap [rad] the lift curve is read at.

        Parameters
        ----------
        fin, flap : float
            Fin and flap angles [rad]; τ is :attr:`flap_effectiveness`.
        """
        return fin + self.flap_effectiveness * flap

    def lift_force(self, fin: float, flap: float, speed: float, rho: float) -> float:
        """Upward lift of all ``count`` foils together [N] (paper eq. 3) at the effective angle.

        Parameters
        ----------
        fin, flap : float
            Fin and flap angles [rad], combined by :meth:`effective_angle`.
        speed : float
            Inflow speed U at the foil [m/s].
        rho : float
            Water density [kg/m³].
        """
        return _total_lift(self.count, self.area, speed, rho, self.lift.value(self.effective_angle(fin, flap)))


@dataclass(frozen=True)
class TrimTab:
    """A transom trim tab (interceptor-like flap that can only push the stern up).

    Parameters
    ----------
    span, chord : float
        Tab span and chord of one tab [m].
    lift : LiftCurve
        ``C_L`` on the tab area versus deflection [rad]; strictly increasing.
    drive : HingeMomentModel
        Servo moment constants on the tab area.
    x : float
        Longitudinal position of the lift [m] (negative: at the transom).
    count : int
        Number of tabs moving together.
    """

    span: float
    chord: float
    lift: LiftCurve
    drive: HingeMomentModel
    x: float
    count: int = 2

    def __post_init__(self) -> None:
        _positive("tab.span", self.span)
        _positive("tab.chord", self.chord)
        if self.count < 1:
            raise InputError("tab.count", f"must be >= 1, got {self.count}")
        if not self.lift.monotone:
            raise InputError("tab.lift", "a trim-tab lift table must be declared monotone (strictly increasing)")

    @property
    def area(self) -> float:
        """Tab area [m²]."""
        return self.span * self.chord

    def lift_force(self, angle: float, speed: float, rho: float) -> float:
        """Upward lift of all ``count`` tabs together [N] (paper eq. 3, Savitsky–Brown lift).

        Parameters
        ----------
        angle : float
            Tab angle below the hull bottom [rad].
        speed : float
            Ship speed [m/s]: the tab lies in the flow leaving the transom.
        rho : float
            Density of that flow [kg/m³].
        """
        return _total_lift(self.count, self.area, speed, rho, self.lift.value(angle))


def _total_lift(count: int, area: float, speed: float, rho: float, lift_coefficient: float) -> float:
    """n ½ρU² A C_L: the lift of ``count`` identical surfaces [N]."""
    return count * 0.5 * rho * speed * speed * area * lift_coefficient


def default_tfoil(x: float, *, scale: float = 1.0, count: int = 2,
                  geometry: TFoilDescription = WPC86_DESCRIPTION.tfoil) -> TFoil:
    """The paper's T-foil with the documented default lift curve and drive constants.

    Drive constants (full scale, chosen; see docs/actuators.md): fin ∂C_M/∂α equal to
    the 3-D lift slope with l_p = 5 % of the mean chord (shaft close to the centre of
    pressure), j = 2000 kg m² (steel fin plus added inertia), h = 1e4 N m/rad; flap
    hinge-moment slope 0.6 /rad on the flap area with l = flap chord, j = 80 kg m²,
    h = 2e3 N m/rad.

    Parameters
    ----------
    x : float
        Centre of lift at full scale [m].
    scale : float
        Froude scale ratio λ (1 = full scale): lengths ÷λ, areas ÷λ².
    count : int
        Number of foils.
    geometry : TFoilDescription
        Planform and flap chord ratio at full scale (default: ``wpc86``'s).
    """
    _positive("scale", scale)
    area, span = geometry.area / scale**2, geometry.span / scale
    ar = geometry.span**2 / geometry.area
    lift = tfoil_lift_curve(ar)
    fin_slope = whicker_fehlner_slope(math.degrees(NACA2412_SLOPE_PER_DEG), ar)
    mean_chord = geometry.area / geometry.span
    fin = HingeMomentModel(moment_slope=fin_slope, lever=0.05 * mean_chord, inertia=2000.0, recovery=1.0e4)
    flap = HingeMomentModel(moment_slope=0.6, lever=geometry.flap_chord_ratio * mean_chord, inertia=80.0,
                            recovery=2.0e3)
    if scale != 1.0:
        fin, flap = fin.scaled(scale), flap.scaled(scale)
    return TFoil(area=area, span=span, flap_chord_ratio=geometry.flap_chord_ratio, lift=lift, fin_drive=fin,
                 flap_drive=flap, x=x / scale, count=count)


def default_trim_tab(x: float, *, scale: float = 1.0, count: int = 2,
                     geometry: TrimTabDescription = WPC86_DESCRIPTION.tab) -> TrimTab:
    """The paper's trim tab with the Savitsky–Brown lift and documented drive constants.

    Drive constants (full scale, chosen): ∂C_M/∂α = the tab lift slope
    (0.046 /deg = 2.64 /rad) with l_q = 25 % of the tab chord, j = 1000 kg m², h = 1e4 N m/rad.

    Parameters
    ----------
    x : float
        Tab lift position at full scale [m] (negative).
    scale : float
        Froude scale ratio λ.
    count : int
        Number of tabs.
    geometry : TrimTabDescription
        Span and chord at full scale (default: ``wpc86``'s).
    """
    _positive("scale", scale)
    drive = HingeMomentModel(moment_slope=math.degrees(SAVITSKY_BROWN_PER_DEG), lever=0.25 * geometry.chord,
                             inertia=1000.0, recovery=1.0e4)
    if scale != 1.0:
        drive = drive.scaled(scale)
    return TrimTab(span=geometry.span / scale, chord=geometry.chord / scale, lift=trim_tab_lift_curve(), drive=drive,
                   x=x / scale, count=count)
