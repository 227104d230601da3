"""Build the report model of a study and write it as one self-contained HTML file."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

from ..constants import KNOT
from ..errors import RideControlError
from ..io import write_text
from ..study.layout import PAPER_CASE_SUMMARY, ROBUSTNESS, TABLE4, table_names
from ..vessel.vessel import BUILTIN_VESSELS, builtin_data_path, load_vessel
from .folder import sha256_of
from .limits import limits_section
from .loading import StudyData, controller_names, find_controllers, load_study, study_vessel_name
from .model import Cell, Problem, Report, Section, Table
from .render import VERSION, render_html
from .sections import (comparison_section, controller_section, rao_section, sea_section, spread_section,
                       text_table, time_history_section, vessel_section)

RECORDED_OPTIONS: tuple[str, ...] = ("seed", "noise_seed", "duration", "dt", "spectrum", "random_amplitudes",
                                     "start_time", "control_dt", "allocator", "uncertainty", "model",
                                     "model_scale", "heave_noise", "pitch_noise")
"""Attributes of the study's files listed in the provenance block when present."""


def load_study_vessel(data: StudyData, vessel_name: str | None):
    """The study's vessel, with a sentence saying where the name came from.

    Parameters
    ----------
    data : StudyData
        The loaded study (a problem is recorded when the vessel cannot be loaded).
    vessel_name : str or None
        Name or data file given by the user; default: the one the runs record, else ``wpc86``.

    Returns
    -------
    (Vessel or None, str)
        The vessel and the sentence.
    """
    recorded = study_vessel_name(data)
    name = vessel_name or recorded or "wpc86"
    if vessel_name:
        note = f"Vessel {name}, as given by --vessel."
    elif recorded:
        note = f"Vessel {name}, as recorded in the runs."
    else:
        note = (f"The study's files do not record the vessel; {name} (the default of every study command) is "
                "assumed — give --vessel if the study used another.")
    try:
        return load_vessel(name), note
    except (RideControlError, OSError, ValueError) as exc:
        data.folder.problems.append(Problem(name, f"vessel could not be loaded ({exc})"))
        return None, note + " It could not be loaded, so its particulars and RAOs are left out."


def provenance_section(data: StudyData, vessel, command: str, when: dt.datetime) -> Section:
    """Version, options, seeds, the files' SHA-256 and the date.

    Parameters
    ----------
    data : StudyData
        The loaded study; its recorded options and file hashes are read.
    vessel : Vessel or None
        The vessel (its data file is hashed when it is a built-in).
    command : str
        The command line that made the report.
    when : datetime.datetime
        Time the report was made (UTC).

    Returns
    -------
    Section
        ``provenance``: how the report and the study were made, and the SHA-256 of every file read.
    """
    rows = [("report made by", f"ridecontrol {VERSION}"), ("date (UTC)", when.strftime("%Y-%m-%d %H:%M:%S")),
            ("command", command), ("study", f"{', '.join(data.kinds)} in {data.folder.root}")]
    sources = {PAPER_CASE_SUMMARY: data.summary, table_names(TABLE4)[0]: data.grid,
               table_names(ROBUSTNESS)[0]: data.monte_carlo,
               **{f"run {k}": ds for k, ds in data.runs.items()}}
    recorded: dict[str, list[str]] = {}
    for name, ds in sources.items():
        options = ", ".join(f"{k} = {ds.attrs[k]}" for k in RECORDED_OPTIONS if ds is not None and k in ds.attrs)
        if options:
            recorded.setdefault(options, []).append(name)
    rows += [(f"options recorded in {', '.join(names)}", options) for options, names in recorded.items()]
    hashes = dict(data.folder.hashes)
    hashes.update({str(f.path): f.sha256 for f in data.controllers.values()})
    if vessel is not None and vessel.name in BUILTIN_VESSELS:
        path = builtin_data_path(vessel.name)
        hashes[f"{path.name} (built-in vessel data)"] = sha256_of(path)
    hash_rows = [[Cell(name), Cell(digest)] for name, digest in sorted(hashes.items())]
    return Section("provenance", "Provenance", tables=[
        text_table("How this report and its study were made", rows),
        Table("SHA-256 of every data file read", ["file", "SHA-256"], hash_rows)])


def build_report(path: str | Path, design_cache: str | Path | None = None, vessel_name: str | None = None,
                 command: str = "ridecontrol report", when: dt.datetime | None = None) -> Report:
    """The report model of a study: every section, and the files that could not be used.

    Parameters
    ----------
    path : str or path
        Output folder of ``demo``, ``table4`` or ``robustness``, or a ``simulate`` NetCDF.
    design_cache : str or path, optional
        Folder of the study's designed controllers (searched after the study folder).
    vessel_name : str, optional
        Vessel of the study when its files do not record it.
    command : str
        Command line shown in the provenance block.
    when : datetime.datetime, optional
        Date shown (default: now, UTC).

    Returns
    -------
    Report
        The model, ready for :func:`ridecontrol.report.render.render_html`.
    """
    data = load_study(path)
    vessel, vessel_note = load_study_vessel(data, vessel_name)
    search = [data.folder.root, data.folder.root / "controllers"]
    search += [Path(design_cache)] if design_cache is not None else []
    find_controllers(data, controller_names(data, vessel), search)
    attrs = data.scenario_attrs
    scale = float(attrs.get("model_scale", 1.0))
    speed = float(attrs["speed"]) * scale**0.5 if "speed" in attrs else None
    sections = [vessel_section(vessel, speed, vessel_note), sea_section(data),
                rao_section(data, vessel, speed), controller_section(data), comparison_section(data),
                time_history_section(data), spread_section(data), limits_section(data, vessel),
                provenance_section(data, vessel, command, when or dt.datetime.now(dt.timezone.utc))]
    title = f"Ride control study: {', '.join(data.kinds)}"
    if speed is not None and "hs" in attrs:
        title += f" — Hs {float(attrs['hs']) * scale:.3g} m, {speed / KNOT:.1f} kn" + (" full scale" if scale != 1 else "")
    return Report(title, str(Path(path)), data.kinds, sections, data.folder.problems)


def write_report(path: str | Path, output: str | Path, **options) -> tuple[Path, Report]:
    """Build the report of a study and write it as one HTML file (atomically).

    Parameters
    ----------
    path : str or path
        The study's output folder or simulate file.
    output : str or path
        HTML file to write.
    **options
        Passed to :func:`build_report`.

    Returns
    -------
    (pathlib.Path, Report)
        The file written and the model it shows.
    """
    report = build_report(path, **options)
    return write_text(render_html(report), output), report


__all__ = ["RECORDED_OPTIONS", "build_report", "load_study_vessel", "provenance_section", "write_report"]
