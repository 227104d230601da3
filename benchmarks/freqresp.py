"""Benchmark: the fast-path frequency response against python-control's, on the WPC design grid.

μ analysis and D–K iteration evaluate large closed loops at every frequency of the
design grid many times per design (:mod:`ridecontrol.robust.freqresp` is that fast
path). This script times, on the wpc86 design case (41 kn, NATO sea state 5, the CLI's
default weights):

1. the generalised plant ``P`` (Δ, performance and control channels);
2. the first D–K closed loop ``N = F_l(P, K)`` (``K`` the unscaled H∞ K-step, as
   ``musyn``'s first iteration), on the design grid and on the denser check grid
   ``musyn`` fits the D scales against;
3. the 4-state vessel on the 600-point encounter grid of ``closed_loop_rms`` (what
   the RMS baseline tuning evaluates thousands of times);

each with python-control's ``StateSpace.frequency_response`` and ``StateSpace.__call__``
and with :func:`ridecontrol.robust.freqresp.freqresp`, best of ``--repeat`` runs, and
prints the largest relative difference between the evaluators. Times are of this
machine under whatever load it carries (printed, not asserted).

Then (unless ``--skip-dk``) it runs ``musyn`` on the S&P distillation problem of
``benchmarks/musyn.py`` twice, once as shipped and once with python-control's
``__call__`` in place of the fast path inside ``ridecontrol.robust.musyn``, and prints
both peak μ values: D–K iteration amplifies the 1e-14 differences between the two
evaluators, so swapping them would change the published μ figures.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/freqresp.py [--repeat 5] [--skip-dk]
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import importlib  # noqa: E402
import importlib.util  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import control  # noqa: E402
import numpy as np  # noqa: E402

from ridecontrol import load_vessel  # noqa: E402
from ridecontrol.constants import knots_to_ms  # noqa: E402
from ridecontrol.design.case import design_case  # noqa: E402
from ridecontrol.design.plant import design_frequency_grid, weighted_generalised_plant  # noqa: E402
from ridecontrol.model.dofs import CONTROL_INPUTS, MOTIONS  # noqa: E402
from ridecontrol.model.statespace import vessel_statespace  # noqa: E402
from ridecontrol.robust.freqresp import freqresp  # noqa: E402
from ridecontrol.robust.hinf import hinf_synthesis  # noqa: E402
from ridecontrol.robust.interconnect import closed_loop  # noqa: E402
from ridecontrol.waves import nato_sea_state  # noqa: E402

EVALUATORS: dict[str, Callable[[control.StateSpace, np.ndarray], np.ndarray]] = {
    "python-control frequency_response": lambda sys, w: np.moveaxis(
        np.asarray(sys.frequency_response(w, squeeze=False).complex), -1, 0),
    "python-control __call__": lambda sys, w: np.moveaxis(np.asarray(sys(1j * w, squeeze=False)), -1, 0),
    "fast path (robust.freqresp)": freqresp,
}


def best_time(evaluate: Callable[[control.StateSpace, np.ndarray], np.ndarray], sys: control.StateSpace,
              omega: np.ndarray, repeat: int) -> tuple[float, np.ndarray]:
    """Shortest wall time of ``repeat`` evaluations [s] and the response."""
    best, response = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        response = evaluate(sys, omega)
        best = min(best, time.perf_counter() - t0)
    return best, response


def cases() -> list[tuple[str, control.StateSpace, np.ndarray]]:
    """The systems and grids timed (module docstring)."""
    sea = nato_sea_state(5)
    case = design_case(load_vessel("wpc86").at(knots_to_ms(41.0)), sea.hs, sea.tp, sea_state_number=5)
    gp = weighted_generalised_plant(case)
    grid = design_frequency_grid(case.coefficients, case.band)
    N = closed_loop(gp.P, hinf_synthesis(gp.P, 2, 2).K, 2, 2)
    dense = np.logspace(np.log10(grid[0]) - 1.0, np.log10(grid[-1]) + 1.0, 4 * grid.size + 80)
    vessel = vessel_statespace(case.coefficients)[list(MOTIONS), list(CONTROL_INPUTS)]
    return [("generalised plant P, design grid", gp.P, grid),
            ("closed loop N = F_l(P, K), design grid", N, grid),
            ("closed loop N, D-scale check grid", N, dense),
            ("vessel (closed_loop_rms), encounter grid", vessel, case.encounter_grid)]


def distillation_mu(evaluator: Callable[[control.StateSpace, np.ndarray], np.ndarray]) -> float:
    """Peak μ of ``musyn`` on the distillation benchmark with ``evaluator`` as its frequency response."""
    # importlib: ridecontrol.robust re-exports the function musyn under the module's name.
    module = importlib.import_module("ridecontrol.robust.musyn")
    spec = importlib.util.spec_from_file_location("bench_musyn", Path(__file__).with_name("musyn.py"))
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    shipped = module.freqresp
    module.freqresp = evaluator  # the experiment: one evaluator swapped, everything else as shipped
    try:
        return float(module.musyn(bench.distillation_plant(), 2, 2, bench.BLOCKS, bench.DESIGN_GRID).mu)
    finally:
        module.freqresp = shipped


def main() -> None:
    """Time every evaluator on every case and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per timing (the best is printed)")
    parser.add_argument("--skip-dk", action="store_true", help="skip the D-K runs with swapped evaluators")
    args = parser.parse_args()
    for label, sys, omega in cases():
        print(f"{label}: {sys.nstates} states, {sys.noutputs}x{sys.ninputs}, {omega.size} frequencies")
        times, responses = {}, {}
        for name, evaluate in EVALUATORS.items():
            times[name], responses[name] = best_time(evaluate, sys, omega, args.repeat)
        fast = times["fast path (robust.freqresp)"]
        reference = responses["python-control frequency_response"]
        for name in EVALUATORS:
            diff = np.max(np.abs(responses[name] - reference)) / np.max(np.abs(reference))
            print(f"  {name:<36} {1e3 * times[name]:9.2f} ms  ({times[name] / fast:6.1f}x fast path)  "
                  f"max rel. difference {diff:.1e}")
    if not args.skip_dk:
        print("D-K on S&P distillation (benchmarks/musyn.py), peak mu upper of the best iterate:")
        for name in ("fast path (robust.freqresp)", "python-control __call__"):
            print(f"  {name:<36} {distillation_mu(EVALUATORS[name]):.4f}")


if __name__ == "__main__":
    main()
