"""Robust control: D–K and D–G–K μ-synthesis, with the μ analysis of :mod:`.mu`.

:mod:`ridecontrol.robust.mu` is the canonical home of the μ analysis
(``from ridecontrol.robust.mu import mussv``); this package re-exports its two entry
points and their result types for convenience. The synthesis modules are
:mod:`.musyn` (the D–K / D–G–K loop), :mod:`.hinf` (the H∞ K-step), :mod:`.dfit`
(D-scale fits), :mod:`.dgk` (the G-step), :mod:`.freqresp` and :mod:`.interconnect`
(generic interconnections of state-space systems).
"""

from __future__ import annotations

from .mu import BranchResult, MuResult, mu_branch_and_bound, mussv
from .musyn import MusynResult, musyn

__all__ = ["BranchResult", "MuResult", "MusynResult", "mu_branch_and_bound", "mussv", "musyn"]
