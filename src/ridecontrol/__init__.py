"""ridecontrol: design, verify and simulate ride control systems of fast vessels.

The default vessel is ``wpc86``, the wave-piercing catamaran of Zhu & Ma (2019),
with two bow T-foils and two transom trim tabs. See ``docs/`` for each capability,
and ``docs/architecture.md`` for how the packages are layered.
"""

from __future__ import annotations

from .version import __version__

__all__ = ["__version__", "load_vessel"]


def __getattr__(name: str):
    """``ridecontrol.load_vessel``, imported on first use (PEP 562).

    Importing the package must not load numpy: the command-line tool sets the BLAS
    thread count (one thread; ``ridecontrol.cli.main``) before numpy starts, and
    every ``ridecontrol.*`` import runs this file first. A multi-threaded BLAS is
    slower on ridecontrol's small problems and rounds differently in the MPC.

    Parameters
    ----------
    name : str
        Attribute asked for.

    Returns
    -------
    object
        :func:`ridecontrol.vessel.vessel.load_vessel` for ``"load_vessel"``.
    """
    if name == "load_vessel":
        from .vessel.vessel import load_vessel  # lazy: numpy must not load before the CLI sets BLAS threads

        return load_vessel
    raise AttributeError(f"module 'ridecontrol' has no attribute {name!r}")
