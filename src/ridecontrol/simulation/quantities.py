"""The one catalogue of the quantities a run writes or is summarised by: name, units, long name.

Every simulation record (``simulate``'s NetCDF), the closed loop's actuator
log and the study's summary metrics take their units and long names from
here, so a variable is described once whichever layer writes it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["QUANTITIES", "Quantity", "quantities_of"]


@dataclass(frozen=True)
class Quantity:
    """A named quantity of a run.

    Parameters
    ----------
    name : str
        Variable name in the datasets.
    units : str
        Units as written in the datasets' ``units`` attribute (see ``scaling.FROUDE_POWER``).
    long_name : str
        Description, the datasets' ``long_name`` attribute.
    record : str
        Where it is written: ``"motion"`` (every simulation record), ``"actuation"``
        (the closed loop's actuator log) or ``"summary"`` (one figure per run).
    """

    name: str
    units: str
    long_name: str
    record: str


QUANTITIES: tuple[Quantity, ...] = (
    Quantity("wave_elevation", "m", "wave elevation at the origin, moving with the ship", "motion"),
    Quantity("heave", "m", "heave, positive up", "motion"),
    Quantity("pitch", "rad", "pitch, positive bow down", "motion"),
    Quantity("heave_velocity", "m/s", "heave velocity", "motion"),
    Quantity("pitch_velocity", "rad/s", "pitch velocity", "motion"),
    Quantity("heave_acceleration", "m/s^2", "heave acceleration", "motion"),
    Quantity("pitch_acceleration", "rad/s^2", "pitch acceleration", "motion"),
    Quantity("wave_force", "N", "wave excitation force F3", "motion"),
    Quantity("wave_moment", "N m", "wave excitation moment F5", "motion"),
    Quantity("fin_angle", "rad", "achieved T-foil fin angle", "actuation"),
    Quantity("flap_angle", "rad", "achieved T-foil flap angle", "actuation"),
    Quantity("tab_angle", "rad", "achieved trim-tab angle", "actuation"),
    Quantity("demanded_force", "N", "heave force demanded by the controller", "actuation"),
    Quantity("demanded_moment", "N m", "pitch moment demanded by the controller", "actuation"),
    Quantity("achieved_force", "N", "heave force of the achieved angles, less that of the rest angles", "actuation"),
    Quantity("achieved_moment", "N m", "pitch moment of the achieved angles, less that of the rest angles", "actuation"),
    Quantity("driving_energy", "J", "cumulative servo driving energy of the achieved moves (paper eq. 10-21)", "actuation"),
    Quantity("rms_bow_acceleration", "m/s^2", "RMS vertical acceleration at the bow", "summary"),
    Quantity("msi_bow", "%", "motion sickness incidence at the bow (2 h)", "summary"),
    Quantity("msi_cg", "%", "motion sickness incidence at the CG (2 h)", "summary"),
    Quantity("driving_energy", "J", "servo driving energy over the record", "summary"),
    Quantity("max_fin_angle", "rad", "largest |fin angle|", "summary"),
    Quantity("max_tab_angle", "rad", "largest tab angle", "summary"),
    Quantity("max_fin_rate", "rad/s", "largest |fin rate|", "summary"),
    Quantity("limit_violation", "rad", "largest excess over an angle or rate limit (0 = none)", "summary"),
)
"""Every catalogued quantity; a name may stand once per record (``driving_energy`` is the log's running sum
and the summary's total)."""


def quantities_of(record: str) -> dict[str, tuple[str, str]]:
    """The quantities written to one kind of record, in catalogue order.

    Parameters
    ----------
    record : str
        ``"motion"``, ``"actuation"`` or ``"summary"``.

    Returns
    -------
    dict
        Name → (units, long name).

    Raises
    ------
    ValueError
        If no quantity is written to `record`.
    """
    chosen = {q.name: (q.units, q.long_name) for q in QUANTITIES if q.record == record}
    if not chosen:
        kinds = sorted({q.record for q in QUANTITIES})
        raise ValueError(f"record: {record!r} is not one of {', '.join(kinds)}")
    return chosen
