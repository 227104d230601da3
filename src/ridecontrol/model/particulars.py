"""The default reference vessel ``wpc86`` (read from the shipped ``data/wpc86.toml``) and the paper's speeds.

Published (SPEC §3): an 86 m wave-piercing catamaran of Harbin Engineering
University — LOA 90 m, LWL 85.66 m, overall beam 25.96 m, draft 2.6 m,
displacement 740 t, design case 40 kn in sea state 5, head seas.

Chosen here (documented in ``docs/vessel.md``): the demihull waterline beam, the
hull spacing, the longitudinal centre of gravity, the vertical centre of gravity,
the pitch radius of gyration and the actuator positions. Every number lives in
``src/ridecontrol/data/wpc86.toml`` (reference: ``docs/vessel-file.md``); the
constants below are read from it.

Axes (SPEC §2): x forward, y to port, z up, origin on the calm waterline above
the centre of gravity, so the transom is at ``x = -lcg_from_transom``.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..constants import KNOT, PAPER_MODEL_SCALE
from .vessel_file import VesselDescription, read_vessel_file
from .vessel_types import ActuatorLayout, VesselParticulars

WPC86_FILE: Path = Path(__file__).resolve().parent.parent / "data" / "wpc86.toml"
"""The shipped vessel file of ``wpc86``."""

WPC86_DESCRIPTION: VesselDescription = read_vessel_file(WPC86_FILE)
"""``wpc86`` as its vessel file describes it (particulars, hull, speeds, actuators)."""

WPC86: VesselParticulars = WPC86_DESCRIPTION.particulars
"""Default reference vessel (SPEC §3)."""

WPC86_ACTUATORS: ActuatorLayout = WPC86_DESCRIPTION.layout
"""Default actuator layout of ``wpc86``."""

PAPER_MODEL_SPEEDS_MS: tuple[float, ...] = (1.952, 2.469, 3.086, 3.704, 4.497)
"""The paper's five towing-tank model speeds [m/s], at model scale :data:`~ridecontrol.constants.PAPER_MODEL_SCALE`."""

PAPER_SPEEDS_KN: tuple[float, ...] = tuple(round(v * math.sqrt(PAPER_MODEL_SCALE) / KNOT, 2)
                                           for v in PAPER_MODEL_SPEEDS_MS)
"""The paper's five model speeds at full scale [kn], to 0.01 kn: 17.8, 22.51, 28.14, 33.77, 41.0."""

WPC86_DESIGN_SPEED_KN: float = PAPER_SPEEDS_KN[-1]
"""Design speed [kn]: the paper's model speed 4.497 m/s at scale 22 (21.09 m/s), 41.0 kn."""

WPC86_SPEEDS_MS: tuple[float, ...] = WPC86_DESCRIPTION.speeds_ms
"""Full-scale speeds [m/s] of the shipped hydrodynamic data (``speeds_ms`` of ``wpc86.toml``): zero, and
the paper's five model speeds times √22 to 1 mm/s (9.156, 11.581, 14.475, 17.373, 21.093)."""

__all__ = ["PAPER_MODEL_SPEEDS_MS", "PAPER_SPEEDS_KN", "WPC86", "WPC86_ACTUATORS", "WPC86_DESCRIPTION",
           "WPC86_DESIGN_SPEED_KN", "WPC86_FILE", "WPC86_SPEEDS_MS", "ActuatorLayout", "VesselParticulars"]
