"""One self-contained HTML report of a study's outputs (``ridecontrol report``).

:func:`build_report` reads a study folder into a :class:`Report` (recording files
that are missing or unreadable), :func:`render_html` renders it with the package's
Jinja2 template, :func:`write_report` does both and writes the file.
"""

from .build import build_report, write_report
from .model import Report
from .render import render_html

__all__ = ["Report", "build_report", "render_html", "write_report"]
