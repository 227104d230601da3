"""Render a :class:`~ridecontrol.report.model.Report` to HTML with the package's Jinja2 template."""

from __future__ import annotations

from importlib import metadata, resources

import jinja2

from .model import Report

VERSION: str = metadata.version("ridecontrol")
"""Version of the installed package, printed on every report (read from its metadata: the report
package does not import the top-level package)."""

TEMPLATE = "report.html.j2"
"""Template file in ``ridecontrol/report/templates``."""


def environment() -> jinja2.Environment:
    """Jinja2 environment reading the package's templates, with HTML autoescaping.

    Returns
    -------
    jinja2.Environment
        The environment (strict: an undefined name in the template is an error).
    """
    folder = resources.files("ridecontrol.report") / "templates"
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(folder)), autoescape=True,
                              undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)


def render_html(report: Report) -> str:
    """The report as one self-contained HTML page.

    Parameters
    ----------
    report : Report
        The model (from :func:`ridecontrol.report.build.build_report`).

    Returns
    -------
    str
        HTML text; figures are data URIs, styles inline, no script and no external reference.
    """
    return environment().get_template(TEMPLATE).render(report=report, version=VERSION)


__all__ = ["TEMPLATE", "environment", "render_html"]
