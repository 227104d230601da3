"""One self-contained HTML report of a study's outputs (``ridecontrol report``).

See ``docs/report.md``. Each public name is defined in one module and re-exported here.

build_report (:mod:`.build`)
    Read a study folder into a :class:`Report`, recording files that are missing or unreadable.
render_html (:mod:`.render`)
    Render a :class:`Report` with the package's Jinja2 template.
write_report (:mod:`.build`)
    Build and render the report of a folder and write the file.
Report (:mod:`.model`)
    The report's sections, figures, tables and provenance.
"""

from .build import build_report, write_report
from .model import Report
from .render import render_html

__all__ = ["Report", "build_report", "render_html", "write_report"]
