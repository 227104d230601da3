"""``ridecontrol report``: one self-contained HTML report of a study's outputs."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

import click

from ..report import write_report
from ..study.layout import REPORT_FILE


def default_output(path: Path) -> Path:
    """Where the report goes by default: ``report.html`` in a folder, ``<stem>_report.html`` beside a file.

    Parameters
    ----------
    path : pathlib.Path
        The study folder or simulate NetCDF.

    Returns
    -------
    pathlib.Path
        The HTML file.
    """
    return path.with_name(path.stem + "_report.html") if path.is_file() else path / REPORT_FILE


@click.command("report")
@click.argument("path", type=click.Path(path_type=Path))
@click.option("--output", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="HTML file to write [default: PATH/report.html, or <stem>_report.html beside a NetCDF].")
@click.option("--design-cache", type=click.Path(file_okay=False), default=".ridecontrol/controllers",
              show_default=True, help="Folder of the study's designed controllers (for their design figures).")
@click.option("--vessel", "vessel_name", default=None,
              help="Vessel of the study when its files do not record it (table4, robustness) [default: wpc86].")
def report(path: Path, output: Path | None, design_cache: str, vessel_name: str | None) -> None:
    """Write one self-contained HTML report of a demo, table4 or robustness folder, or a simulate NetCDF."""
    target = output or default_output(path)
    command = "ridecontrol " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if sys.argv[1:2] == ["report"] \
        else f"ridecontrol report {shlex.quote(str(path))}"
    written, model = write_report(path, target, design_cache=design_cache, vessel_name=vessel_name,
                                  command=command)
    for problem in model.problems:
        click.echo(f"warning: {problem.file}: {problem.reason}", err=True)
    click.echo(f"wrote {written} ({len(model.sections)} sections, {len(model.problems)} file problem"
               f"{'' if len(model.problems) == 1 else 's'})")


__all__ = ["default_output", "report"]
