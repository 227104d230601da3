"""The limits check of the report: largest angles and rates, time at the stops, excess over a limit.

Each run is checked against the limits it was flown with (stored in the record, the
rule of the summary's ``limit_violation`` too). From the time histories when the
study kept them (demo, simulate); otherwise from
the summary metrics of the study's NetCDF (table4), which record the fin and tab
angles, the fin rate and the largest excess but not the time at the stops.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..model.particulars import WPC86_ACTUATORS
from ..model.vessel_types import ActuatorLayout
from ..simulation.closedloop import flown_limits, limit_excess
from ..study.layout import PAPER_CASE_SUMMARY, TABLE4, UNCONTROLLED, table_names
from .loading import StudyData
from .model import Cell, Section, Table, number_cell

ANGLES: tuple[str, ...] = ("fin_angle", "flap_angle", "tab_angle")
STOP_TOLERANCE = math.radians(0.01)
"""An actuator within 0.01° of an angle limit counts as at its stop."""


def run_limits(ds: xr.Dataset, layout: ActuatorLayout = WPC86_ACTUATORS) -> dict[str, np.ndarray | float]:
    """Largest |angle|, largest |rate|, % of time at a stop (per actuator) and the largest excess of one run.

    Parameters
    ----------
    ds : xarray.Dataset
        A closed-loop time history (``fin_angle``, ``flap_angle``, ``tab_angle`` over ``time``),
        at the scale recorded in its ``model_scale`` attribute.
    layout : ActuatorLayout
        The vessel's actuators, whose default limits are checked when the record carries none (default
        ``wpc86``'s); a record's own limits (those it was flown against) come first, as in the summary
        (:func:`ridecontrol.simulation.closedloop.flown_limits`).

    Returns
    -------
    dict
        ``max_angle``, ``min_angle``, ``max_rate`` [rad, rad/s] and ``at_stop`` [%] as arrays over
        (fin, flap, tab); ``excess`` [rad], 0 when no limit is exceeded.
    """
    limits = flown_limits(ds, layout=layout)
    time = ds["time"].values
    angles = np.stack([ds[n].values for n in ANGLES], axis=1)
    dt = float(time[1] - time[0]) if len(time) > 1 else 1.0
    lower, upper = np.asarray(limits.lower), np.asarray(limits.upper)
    at_stop = (angles <= lower + STOP_TOLERANCE) | (angles >= upper - STOP_TOLERANCE)
    rates = np.abs(np.diff(angles, axis=0)) / dt if len(time) > 1 else np.zeros((1, 3))
    return {"max_angle": angles.max(axis=0), "min_angle": angles.min(axis=0), "max_rate": rates.max(axis=0),
            "at_stop": 100.0 * at_stop.mean(axis=0), "excess": limit_excess(ds, limits)}


RUN_HEADERS = ["run", "fin [deg]", "flap [deg]", "tab [deg]", "max |fin rate| [deg/s]", "max |flap rate| [deg/s]",
               "max |tab rate| [deg/s]", "at the stops fin / flap / tab [% of time]", "limit excess [deg]"]


def run_limit_row(label: str, ds: xr.Dataset, layout: ActuatorLayout = WPC86_ACTUATORS) -> list[Cell]:
    """One row of the limits table from a time history.

    Parameters
    ----------
    label : str
        Run label.
    ds : xarray.Dataset
        The run.
    layout : ActuatorLayout
        The vessel's actuators (default ``wpc86``'s).

    Returns
    -------
    list of Cell
        Angles as ``min…max``, rates, time at the stops and the excess.
    """
    lim = run_limits(ds, layout)
    ranges = [Cell(f"{math.degrees(lo):.2f}…{math.degrees(hi):.2f}") for lo, hi in zip(lim["min_angle"], lim["max_angle"])]
    rates = [number_cell(math.degrees(r)) for r in lim["max_rate"]]
    stops = Cell(" / ".join(f"{p:.1f}" for p in lim["at_stop"]))
    return [Cell(label)] + ranges + rates + [stops, number_cell(math.degrees(lim["excess"]))]


SUMMARY_COLUMNS: tuple[tuple[str, str], ...] = (
    ("max_fin_angle", "max |fin| [deg]"), ("max_tab_angle", "max tab [deg]"),
    ("max_fin_rate", "max |fin rate| [deg/s]"), ("limit_violation", "limit excess [deg]"),
)
"""(summary metric, column title) of the limits table made from summary files."""


def summary_limit_rows(summary: xr.Dataset, prefix: str = "") -> list[list[Cell]]:
    """Rows of the limits table from a summary over ``run`` (controlled runs only).

    Parameters
    ----------
    summary : xarray.Dataset
        Summary metrics over ``run`` (angles in rad, rates in rad/s).
    prefix : str
        Put before the run label (e.g. the grid case).

    Returns
    -------
    list of list of Cell
        One row per controlled run.
    """
    rows = []
    for run in summary["run"].values:
        if str(run) == UNCONTROLLED:
            continue
        s = summary.sel(run=run)
        rows.append([Cell(f"{prefix}{run}")] + [number_cell(math.degrees(float(s[m]))) if m in s else Cell("—")
                                                for m, _ in SUMMARY_COLUMNS])
    return rows


def limits_section(data: StudyData, vessel=None) -> Section:
    """The limits check: from the runs when kept, else from the summary files.

    Parameters
    ----------
    data : StudyData
        The loaded study; its runs, summary file and table4 grid are read.
    vessel : ridecontrol.vessel.vessel.Vessel, optional
        The study's vessel, whose actuator limits a run that carries none is checked against (None:
        ``wpc86``'s); a run is checked against the limits it was flown with.

    Returns
    -------
    Section
        ``limits``: actuator angles, rates and time at the stops.
    """
    section = Section("limits", "Limits check")
    controlled = {k: ds for k, ds in data.runs.items()
                  if str(ds.attrs.get("controller_kind", UNCONTROLLED)) != UNCONTROLLED
                  and all(n in ds for n in ANGLES)}
    if controlled:
        layout = vessel.actuator_layout if vessel is not None else WPC86_ACTUATORS
        rows = [run_limit_row(label, ds, layout) for label, ds in controlled.items()]
        section.tables.append(Table("Actuator angles, rates and time at the stops (whole record)", RUN_HEADERS, rows,
                                    ", ".join(f"runs of {k}" for k in controlled),
                                    "At a stop: within 0.01° of an angle limit. Excess: the largest amount by "
                                    "which an angle or a step's rate went past its limit (0 = within every limit)."))
    elif data.summary is not None:
        section.tables.append(Table("Actuator use (from the summary file)", ["run"] + [t for _, t in SUMMARY_COLUMNS],
                                    summary_limit_rows(data.summary), PAPER_CASE_SUMMARY))
    if data.grid is not None:
        rows = [r for c in data.grid["case"].values
                for r in summary_limit_rows(data.grid.sel(case=c), prefix=f"{c}: ")]
        section.tables.append(Table("Actuator use per grid case", ["case: run"] + [t for _, t in SUMMARY_COLUMNS],
                                    rows, table_names(TABLE4)[0], "table4 keeps no time histories, so the time at the stops "
                                                       "is not known for its cases."))
    if section.empty:
        section.paragraphs.append("No controlled time history or summary file to check the limits with.")
    return section


__all__ = ["ANGLES", "RUN_HEADERS", "STOP_TOLERANCE", "SUMMARY_COLUMNS", "limits_section", "run_limit_row",
           "run_limits", "summary_limit_rows"]
