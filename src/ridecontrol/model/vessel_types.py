"""The vessel's particulars and actuator layout: the data types a vessel file fills.

Axes (SPEC §2): x forward, y to port, z up, origin on the calm waterline above
the centre of gravity, so the transom is at ``x = -lcg_from_transom``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from ..constants import RHO_SEAWATER


@dataclass(frozen=True)
class VesselParticulars:
    """Main particulars of a catamaran.

    Parameters
    ----------
    name : str
        Identifier.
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
