"""ridecontrol: design, verify and simulate ride control systems of fast vessels.

The default vessel is ``wpc86``, the wave-piercing catamaran of Zhu & Ma (2019),
with two bow T-foils and two transom trim tabs. See ``docs/`` for each capability,
and ``docs/architecture.md`` for how the packages are layered.
"""

from __future__ import annotations

from .vessel.vessel import load_vessel
from .version import __version__

__all__ = ["__version__", "load_vessel"]
