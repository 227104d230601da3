"""Plain tables: rows of cells rendered as Markdown or CSV."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence

__all__ = ["DISPLAY_FACTORS", "DISPLAY_UNITS", "column", "display_unit", "format_cell", "to_csv", "to_markdown",
           "to_text"]

DISPLAY_FACTORS: dict[str, float] = {"m": 1.0, "m/s": 1.0, "m/s²": 1.0, "m/s^2": 1.0, "%": 1.0,
                                     "deg": math.degrees(1.0), "deg/s": math.degrees(1.0), "deg/s²": math.degrees(1.0),
                                     "deg/s^2": math.degrees(1.0)}
"""Factor from the SI value (m…, rad…) to the unit shown: angles are degrees at the user interface."""

DISPLAY_UNITS: dict[str, str] = {"rad": "deg", "rad/s": "deg/s", "rad/s^2": "deg/s^2"}
"""SI unit of a stored value → the unit shown, where they differ (angles: degrees)."""


def display_unit(units: str) -> tuple[str, float]:
    """Unit shown to the user (degrees for angles) and the factor from SI.

    Parameters
    ----------
    units : str
        SI units of the stored value.

    Returns
    -------
    (str, float)
        Display unit and multiplication factor (1 for a unit shown as stored).
    """
    if units not in DISPLAY_UNITS:
        return units, 1.0
    shown = DISPLAY_UNITS[units]
    return shown, DISPLAY_FACTORS[shown]


def column(name: str, title: str, unit: str) -> tuple[str, str, float]:
    """A displayed quantity: its variable, its title with the unit, and the factor to that unit.

    Parameters
    ----------
    name : str
        Variable of the dataset (in SI units).
    title : str
        What the reader sees, without the unit.
    unit : str
        Unit shown, a key of :data:`DISPLAY_FACTORS`.

    Returns
    -------
    (str, str, float)
        ``(name, "title [unit]", factor)``.
    """
    return name, f"{title} [{unit}]", DISPLAY_FACTORS[unit]


def format_cell(value) -> str:
    """Render a cell: floats to four significant figures, everything else with str().

    Parameters
    ----------
    value : object
        Cell content.

    Returns
    -------
    str
        Text of the cell.
    """
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def to_markdown(headers: Sequence[str], rows: Sequence[Sequence]) -> str:
    """A GitHub-flavoured Markdown table (one ``|``-separated line per row, a ``---`` rule under the header).

    Parameters
    ----------
    headers : sequence of str
        Column titles, the header row.
    rows : sequence of sequences
        Table body; floats shown to four significant figures (:func:`format_cell`).

    Returns
    -------
    str
        The table, ending with a newline.
    """
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(format_cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def to_csv(headers: Sequence[str], rows: Sequence[Sequence]) -> str:
    """A CSV table (full precision for floats).

    Parameters
    ----------
    headers : sequence of str
        Column titles, the first CSV record.
    rows : sequence of sequences
        Table body; floats written with ``repr``, so they read back exactly.

    Returns
    -------
    str
        CSV text.
    """
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(headers)
    writer.writerows([[repr(c) if isinstance(c, float) else c for c in row] for row in rows])
    return buf.getvalue()


def to_text(headers: Sequence[str], rows: Sequence[Sequence]) -> str:
    """A fixed-width text table for the terminal.

    Parameters
    ----------
    headers, rows : sequence
        Column titles (above a rule of dashes) and the table body (sequences of cells); the first
        column is left-aligned, the others right-aligned.

    Returns
    -------
    str
        The table.
    """
    cells = [list(headers)] + [[format_cell(c) for c in row] for row in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(headers))]
    lines = ["  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths)))
             for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"
