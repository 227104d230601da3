"""The vessel's particulars, actuators and their layout: the data types a vessel file fills.

Axes (SPEC §2): x forward, y to port, z up, origin on the calm waterline above
the centre of gravity, so the transom is at ``x = -lcg_from_transom``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from ..constants import RHO_SEAWATER

__all__ = ["ActuatorLayout", "Group", "TFoilDescription", "TrimTabDescription", "VesselParticulars", "lumped_position"]


@dataclass(frozen=True)
class VesselParticulars:
    """Main particulars of a catamaran (the ``[particulars]`` table of a vessel file).

    Parameters
    ----------
    name : str
        The vessel's name, which also names its data files (e.g. ``"wpc86"``).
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
class TFoilDescription:
    """One group of T-foils moving together (the ``[tfoil]`` table of a vessel file).

    Parameters
    ----------
    count : int
        Number of foils, port and starboard together.
    x, z : float
        Each foil's centre of lift in body axes [m], ahead of the CG and below the hull.
    area, span, root_chord, tip_chord : float
        Planform of one foil, fin + flap [m², m, m, m].
    section : str
        Section name (informational; the lift curve is NACA 2412-like).
    flap_chord_ratio : float
        Flap chord over foil chord, in (0, 1).
    fin_angle_deg, flap_angle_deg : tuple of 2 float
        Angle limits (lower, upper) [deg].
    fin_rate_deg_s, flap_rate_deg_s : float
        Rate limits [deg/s], > 0.
    """

    count: int
    x: float
    z: float
    area: float
    span: float
    root_chord: float
    tip_chord: float
    section: str
    flap_chord_ratio: float
    fin_angle_deg: tuple[float, float]
    flap_angle_deg: tuple[float, float]
    fin_rate_deg_s: float
    flap_rate_deg_s: float


@dataclass(frozen=True)
class TrimTabDescription:
    """One group of trim tabs (or interceptors) moving together, at the transom.

    Parameters
    ----------
    count : int
        Number of tabs across the transom(s).
    x, z : float
        Tab hinge line at the transom, body axes [m].
    span, chord : float
        Size of one tab [m].
    angle_deg : tuple of 2 float
        Angle limits (lower ≥ 0, upper) [deg].
    rate_deg_s : float
        Rate limit [deg/s], > 0.
    """

    count: int
    x: float
    z: float
    span: float
    chord: float
    angle_deg: tuple[float, float]
    rate_deg_s: float


Group = tuple[int, float, float]
"""One group of identical surfaces moving together: ``(count, x, z)`` [-, m, m]."""


def lumped_position(groups: tuple[Group, ...]) -> tuple[int, float, float]:
    """Total count and count-weighted mean x and z of groups of identical surfaces on one command.

    Identical surfaces on one command each give the same lift, so the groups' total
    force is that of ``count`` surfaces and its moment ``−x̄·F`` with the
    count-weighted mean x̄: exact, not an approximation. One group is returned as it is.

    Parameters
    ----------
    groups : tuple of (int, float, float)
        ``(count, x, z)`` of each group, at least one.

    Returns
    -------
    tuple of (int, float, float)
        ``(Σ count, x̄, z̄)``.
    """
    if len(groups) == 1:
        return groups[0]
    n = sum(c for c, _, _ in groups)
    return n, sum(c * x for c, x, _ in groups) / n, sum(c * z for c, _, z in groups) / n


@dataclass(frozen=True)
class ActuatorLayout:
    """Where the ride-control actuators sit, in body axes.

    With several groups of a kind (a vessel file's ``[[tfoil]]`` or ``[[trim_tab]]``
    list: identical surfaces on the kind's one command), the positions and counts
    are the groups' lumped ones (:func:`lumped_position`), exact for the
    commanded force and moment; the passive lift of the foils (damping, pitch
    stiffness, wave force) is summed group by group from :attr:`tfoil_groups`.

    Parameters
    ----------
    tfoil_x, tfoil_z : float
        Position of the T-foil centre of lift [m] (one under each demihull bow).
    tab_x, tab_z : float
        Position of the trim-tab centre of lift [m] (at the transom).
    n_tfoils, n_tabs : int
        Number of T-foils and trim tabs (one per demihull each).
    tfoil : TFoilDescription, optional
        Planform and limits of the T-foils from a vessel file (None: ``wpc86``'s).
    tab : TrimTabDescription, optional
        Size and limits of the trim tabs from a vessel file (None: ``wpc86``'s).
    tfoil_group_positions, tab_group_positions : tuple of (int, float, float)
        ``(count, x, z)`` of each group when there are several (empty: one group, the positions above).
    """

    tfoil_x: float
    tfoil_z: float
    tab_x: float
    tab_z: float
    n_tfoils: int = 2
    n_tabs: int = 2
    tfoil: TFoilDescription | None = None
    tab: TrimTabDescription | None = None
    tfoil_group_positions: tuple[Group, ...] = ()
    tab_group_positions: tuple[Group, ...] = ()

    @property
    def tfoil_groups(self) -> tuple[Group, ...]:
        """``(count, x, z)`` of every group of T-foils (one group unless the vessel file lists several)."""
        return self.tfoil_group_positions or ((self.n_tfoils, self.tfoil_x, self.tfoil_z),)

    @property
    def tab_groups(self) -> tuple[Group, ...]:
        """``(count, x, z)`` of every group of trim tabs (one group unless the vessel file lists several)."""
        return self.tab_group_positions or ((self.n_tabs, self.tab_x, self.tab_z),)

    @property
    def positions(self) -> dict[str, float | int]:
        """Positions and counts under their attribute names (``tfoil_x``, ..., ``n_tabs``)."""
        return {k: getattr(self, k) for k in ("tfoil_x", "tfoil_z", "tab_x", "tab_z", "n_tfoils", "n_tabs")}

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
