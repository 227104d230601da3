"""Motion statistics, motion sickness incidence, run summaries and the tables they are printed in.

See ``docs/metrics.md``. Each public name is defined in one module (listed below) and
re-exported here.

Motions (:mod:`.motions`)
-------------------------
rms, significant_double_amplitude, peak
    Statistics of one record.
vertical_acceleration_at
    The vertical acceleration at a point of the deck from heave and pitch.

Motion sickness (:mod:`.msi`)
-----------------------------
msi_from_record, msi_from_mean_acceleration
    Motion sickness incidence (O'Hanlon & McCauley) of a record or a mean acceleration.

Summaries and tables (:mod:`.summary`, :mod:`.tables`)
------------------------------------------------------
motion_statistics
    RMS, significant and peak values of every motion quantity, and MSI at bow, CG and stern.
to_markdown, to_csv, to_text
    A table of rows in markdown, CSV or plain text.
"""

from __future__ import annotations

from .motions import peak, rms, significant_double_amplitude, vertical_acceleration_at
from .msi import msi_from_mean_acceleration, msi_from_record
from .summary import motion_statistics
from .tables import to_csv, to_markdown, to_text

__all__ = ["motion_statistics", "msi_from_mean_acceleration", "msi_from_record", "peak", "rms",
           "significant_double_amplitude", "to_csv", "to_markdown", "to_text", "vertical_acceleration_at"]
