"""Robust control: D–K and D–G–K μ-synthesis; the μ analysis is its subpackage :mod:`.mu`.

:mod:`ridecontrol.robust.mu` is the one home of the μ analysis
(``from ridecontrol.robust.mu import mussv``); this package does not re-export it.
The synthesis modules are :mod:`.musyn` (the D–K / D–G–K loop), :mod:`.hinf` (the H∞
K-step), :mod:`.dfit` (D-scale fits), :mod:`.dgk` (the G-step), :mod:`.freqresp` and
:mod:`.interconnect` (generic interconnections of state-space systems).

musyn (:mod:`.musyn`)
    D–K / D–G–K μ-synthesis of a generalised plant, keeping the best iterate.
MusynResult (:mod:`.musyn`)
    The synthesised controller, its μ peak and the history of the iterations.
"""

from __future__ import annotations

from .musyn import MusynResult, musyn

__all__ = ["MusynResult", "musyn"]
