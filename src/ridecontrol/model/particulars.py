"""Published and chosen particulars of the default reference vessel ``wpc86``.

Published (SPEC §3): an 86 m wave-piercing catamaran of Harbin Engineering
University — LOA 90 m, LWL 85.66 m, overall beam 25.96 m, draft 2.6 m,
displacement 740 t, design case 40 kn in sea state 5, head seas.

Chosen here (documented in ``docs/vessel.md``): the demihull waterline beam, the
hull spacing, the longitudinal centre of gravity, the vertical centre of gravity,
the pitch radius of gyration and the actuator positions.

Axes (SPEC §2): x forward, y to port, z up, origin on the calm waterline above
the centre of gravity, so the transom is at ``x = -lcg_from_transom``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from ..constants import KNOT, PAPER_MODEL_SCALE, RHO_SEAWATER


@dataclass(frozen=True)
class VesselParticulars:
    """Main particulars of a catamaran.

    Parameters
    ----------
    name : str
        Identifier (``"wpc86"`` for :data:`WPC86`).
    loa, lwl : float
        Length overall and on the waterline [m].
    beam_overall : float
        Overall beam [m].
    draft : float
        Draft of each demihull [m].
    mass : float
        Displacement mass [kg].
    demihull_beam : float
        Waterline beam of one demihull [m].
    hull_spacing : float
        Distance between demihull centrelines [m].
    lcg_from_transom : float
        Longitudinal centre of gravity measured forward of the transom [m].
    kg : float
        Vertical centre of gravity above the keel [m].
    pitch_gyradius : float
        Radius of gyration in pitch about the centre of gravity [m].
    """

    name: str
    loa: float
    lwl: float
    beam_overall: float
    draft: float
    mass: float
    demihull_beam: float
    hull_spacing: float
    lcg_from_transom: float
    kg: float
    pitch_gyradius: float

    @property
    def volume(self) -> float:
        """Displaced volume of both demihulls [m^3] in sea water."""
        return self.mass / RHO_SEAWATER

    @property
    def pitch_inertia(self) -> float:
        """Rigid-body pitch moment of inertia I55 about the CG [kg m^2]."""
        return self.mass * self.pitch_gyradius**2

    @property
    def x_transom(self) -> float:
        """x of the transom in body axes [m] (negative)."""
        return -self.lcg_from_transom

    @property
    def x_bow(self) -> float:
        """x of the forward end of the waterline in body axes [m]."""
        return self.lwl - self.lcg_from_transom

    @property
    def z_cg(self) -> float:
        """z of the centre of gravity in body axes [m] (positive above the waterline)."""
        return self.kg - self.draft


@dataclass(frozen=True)
class ActuatorLayout:
    """Where the ride-control actuators sit, in body axes.

    Parameters
    ----------
    tfoil_x, tfoil_z : float
        Position of the T-foil centre of lift [m] (one under each demihull bow).
    tab_x, tab_z : float
        Position of the trim-tab centre of lift [m] (at the transom).
    n_tfoils, n_tabs : int
        Number of T-foils and trim tabs (one per demihull each).
    """

    tfoil_x: float
    tfoil_z: float
    tab_x: float
    tab_z: float
    n_tfoils: int = 2
    n_tabs: int = 2

    @classmethod
    def from_attributes(cls, attrs: Mapping[str, object]) -> "ActuatorLayout":
        """The layout stored in a hydrodynamic data file's global attributes.

        Parameters
        ----------
        attrs : mapping
            Global attributes with ``tfoil_x``, ``tfoil_z``, ``tab_x``, ``tab_z`` and,
            optionally, ``n_tfoils`` and ``n_tabs`` (default 2: one per demihull).

        Returns
        -------
        ActuatorLayout
            The layout.
        """
        return cls(tfoil_x=float(attrs["tfoil_x"]), tfoil_z=float(attrs["tfoil_z"]),
                   tab_x=float(attrs["tab_x"]), tab_z=float(attrs["tab_z"]),
                   n_tfoils=int(attrs.get("n_tfoils", 2)), n_tabs=int(attrs.get("n_tabs", 2)))


WPC86 = VesselParticulars(
    name="wpc86",
    loa=90.0,
    lwl=85.66,
    beam_overall=25.96,
    draft=2.6,
    mass=740.0e3,
    demihull_beam=4.2,
    hull_spacing=21.0,
    lcg_from_transom=39.0,      # 0.455 LWL: fast catamarans carry their LCG aft of midships
    kg=5.8,
    pitch_gyradius=0.26 * 85.66,  # 0.26 L, inside the usual 0.25-0.27 L
)
"""Default reference vessel (SPEC §3)."""

WPC86_ACTUATORS = ActuatorLayout(
    tfoil_x=32.0,     # 14.66 m aft of the forward end of the waterline
    tfoil_z=-(2.6 + 1.5),  # 1.5 m strut below the keel
    tab_x=WPC86.x_transom,
    tab_z=-2.6,
)
"""Default actuator layout of ``wpc86``."""

PAPER_MODEL_SPEEDS_MS: tuple[float, ...] = (1.952, 2.469, 3.086, 3.704, 4.497)
"""The paper's five towing-tank model speeds [m/s], at model scale :data:`~ridecontrol.constants.PAPER_MODEL_SCALE`."""

PAPER_SPEEDS_KN: tuple[float, ...] = tuple(round(v * math.sqrt(PAPER_MODEL_SCALE) / KNOT, 2)
                                           for v in PAPER_MODEL_SPEEDS_MS)
"""The paper's five model speeds at full scale [kn], to 0.01 kn: 17.8, 22.51, 28.14, 33.77, 41.0."""

WPC86_DESIGN_SPEED_KN: float = PAPER_SPEEDS_KN[-1]
"""Design speed [kn]: the paper's model speed 4.497 m/s at scale 22 (21.09 m/s), 41.0 kn."""

WPC86_SPEEDS_MS: tuple[float, ...] = (0.0, *(round(v * math.sqrt(PAPER_MODEL_SCALE), 3) for v in PAPER_MODEL_SPEEDS_MS))
"""Full-scale speeds [m/s] of the shipped hydrodynamic data, to 1 mm/s: zero, and the paper's
five model speeds times √22 (9.156, 11.581, 14.475, 17.373, 21.093)."""
