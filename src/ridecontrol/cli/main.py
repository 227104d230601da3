"""The ``ridecontrol`` command-line tool: one subcommand per job.

Each subcommand lives in its own module of :mod:`ridecontrol.cli` and is
registered here. Errors raised as :class:`ridecontrol.errors.RideControlError`
are printed as one line and exit with status 2.
"""

from __future__ import annotations

import os
import sys

# The small dense problems of ridecontrol (SB10AD, 4-state updates) run ~15x slower with
# multi-threaded OpenBLAS on this kind of machine; one thread per process unless the user says otherwise.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import click

from ..errors import RideControlError


class _Group(click.Group):
    """Click group that turns ridecontrol errors into one clear line and exit 2."""

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except RideControlError as exc:
            click.echo(f"error: {exc}", err=True)
            sys.exit(2)


@click.group(cls=_Group)
@click.version_option(package_name="ridecontrol")
def cli() -> None:
    """Design, verify and simulate ride control systems of fast vessels."""


def _register() -> None:
    """Attach every subcommand module's command to the group."""
    from importlib import import_module

    for module_name, command_name in _SUBCOMMANDS:
        module = import_module(f"ridecontrol.cli.{module_name}")
        cli.add_command(getattr(module, command_name))


# (module, click command object name). Add a line per subcommand module.
_SUBCOMMANDS: list[tuple[str, str]] = [
    ("design", "design"),
    ("hydro", "hydro"),
    ("simulate", "simulate"),
    ("demo", "demo"),
    ("study", "table4"),
    ("study", "robustness"),
    ("limit", "limit"),
]


def main() -> None:
    """Entry point of the ``ridecontrol`` console script."""
    _register()
    cli()
