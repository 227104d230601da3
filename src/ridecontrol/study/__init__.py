"""Comparison studies: the paper's case and the demo, the Table-4 grid and the robustness Monte Carlo.

See ``docs/studies.md``. Each public name is defined in one module (listed below) and
re-exported here; the output folders' layout is :mod:`.layout` (imported from there).

Design points and controllers (:mod:`.controllers`, :mod:`.design_job`)
-----------------------------------------------------------------------
DesignPoint
    A speed, design sea and uncertainty of one design.
DesignSettings, DesignJob, design_controller
    The options of ``ridecontrol design``, a designed controller and its job.

Paper case and demo (:mod:`.paper_case`, :mod:`.demo`)
------------------------------------------------------
paper_design_point, run_paper_case, PaperCase
    The paper's design point, and every controller flown in one scenario.
DemoSettings, DemoOutcome, run_demo
    The demo (``ridecontrol demo``): the paper case with its figures, tables and report.

Runs (:mod:`.evaluation`)
-------------------------
run_controller
    One closed-loop run of a controller in a scenario, summarised.

Table-4 grid (:mod:`.grid`)
---------------------------
GridCase, GridSettings, run_grid, DEFAULT_GRID
    The grid of sea states and speeds, its settings and its run.

Robustness (:mod:`.robustness`)
-------------------------------
RobustnessSettings, robustness_study, monte_carlo, robustness_verdict
    The Monte Carlo over the uncertain coefficients and its verdict.
"""

from __future__ import annotations

from .controllers import DesignPoint
from .demo import DemoOutcome, DemoSettings, run_demo
from .design_job import DesignJob, DesignSettings, design_controller
from .evaluation import run_controller
from .grid import DEFAULT_GRID, GridCase, GridSettings, run_grid
from .paper_case import PaperCase, paper_design_point, run_paper_case
from .robustness import RobustnessSettings, monte_carlo, robustness_study, robustness_verdict

__all__ = ["DEFAULT_GRID", "DemoOutcome", "DemoSettings", "DesignJob", "DesignPoint", "DesignSettings", "GridCase",
           "GridSettings", "PaperCase", "RobustnessSettings", "design_controller", "monte_carlo", "paper_design_point",
           "robustness_study", "robustness_verdict", "run_controller", "run_demo", "run_grid", "run_paper_case"]
