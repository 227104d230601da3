"""The version of ridecontrol, written once: ``pyproject.toml`` reads it from here.

It sits at the bottom of the layers (``docs/architecture.md``) so that any module
can record it (reports, cached results) without importing the top-level package.
"""

__all__ = ["__version__"]

__version__ = "0.1.0"
