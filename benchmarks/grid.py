"""Benchmark: the Table 4 grid on 1 and on 2 local worker processes (issue 12: measured, not assumed).

Usage::

    .venv/bin/python benchmarks/grid.py [--cases 3:28.14,...] [--duration 300] [--dask]

Runs ``study.grid.run_grid`` on the default Table 4 grid (NATO SSN 3–6 × 28.14
and 41 kn, wpc86, uncontrolled + PD + PD-rms + μ per case, exact allocator) with
``--duration``-second records (300 s by default instead of the table's 1200 s,
so that the whole benchmark takes minutes; the work per case scales with the
record and the structure — 4 closed-loop runs per case, one unit per case — is
that of the real table). Each configuration starts from an empty case folder;
the controllers are designed once beforehand (or reused from ``--cache``) and
are not part of the timing. Configurations: ``--jobs 1`` (in this process) and
``--jobs 2`` (two loky worker processes, pool start-up included); with
``--dask``, also a Dask LocalCluster of 1 and of 2 single-threaded worker
processes on 127.0.0.1. Prints the wall time of each, the speed-up of 2
workers over 1, and checks that every configuration gives identical numbers.
"""

from __future__ import annotations

import argparse
import logging
import os
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from ridecontrol.cli.study import parse_cases  # noqa: E402
from ridecontrol.study.controllers import DesignPoint, cached_controllers  # noqa: E402
from ridecontrol.study.grid import DESIGN_SEA_STATE, GridSettings, run_grid  # noqa: E402
from ridecontrol.vessel.vessel import load_vessel  # noqa: E402
from ridecontrol.waves import nato_sea_state  # noqa: E402


def timed_grid(cases, controllers_for, settings, vessel, **where) -> tuple[float, object]:
    """Wall time of one run of the grid from an empty case folder, and its result."""
    with tempfile.TemporaryDirectory() as outdir:
        start = time.perf_counter()
        result = run_grid(cases, controllers_for, settings, outdir, vessel=vessel, **where)
        return time.perf_counter() - start, result


def dask_grid(n_workers: int, cases, controllers_for, settings, vessel) -> tuple[float, object]:
    """The grid on a LocalCluster of ``n_workers`` single-threaded processes (cluster start-up not timed)."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        return timed_grid(cases, controllers_for, settings, vessel, scheduler=cluster.scheduler_address)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vessel", default="wpc86")
    parser.add_argument("--cases", default=None, help="SSN:KN pairs (default: the Table 4 grid, 8 cases)")
    parser.add_argument("--duration", type=float, default=300.0, help="record per case [s]")
    parser.add_argument("--cache", default=".ridecontrol/controllers", help="design cache")
    parser.add_argument("--dask", action="store_true", help="also on a Dask LocalCluster of 1 and 2 processes")
    args = parser.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")  # the design cache's messages
    vessel = load_vessel(args.vessel)
    cases = parse_cases(args.cases)
    design_sea = nato_sea_state(DESIGN_SEA_STATE)
    files = {}
    for speed in sorted({c.speed for c in cases}):
        files[speed] = cached_controllers(vessel, DesignPoint(speed=speed, sea_state=design_sea),
                                          ("mu", "pd", "pd-rms"), args.cache)

    def controllers_for(case):
        return {k: files[case.speed][k] for k in ("pd", "pd-rms", "mu")}

    settings = GridSettings(vessel=args.vessel, duration=args.duration)
    print(f"{vessel.name}: {len(cases)} cases × 4 runs of {args.duration:g} s (dt {settings.dt} s); "
          f"{os.cpu_count()} CPUs on this machine")
    runs = {"--jobs 1": timed_grid(cases, controllers_for, settings, vessel, n_jobs=1),
            "--jobs 2": timed_grid(cases, controllers_for, settings, vessel, n_jobs=2)}
    if args.dask:
        runs["dask 1 worker"] = dask_grid(1, cases, controllers_for, settings, vessel)
        runs["dask 2 workers"] = dask_grid(2, cases, controllers_for, settings, vessel)
    reference = runs["--jobs 1"][1]
    for label, (seconds, result) in runs.items():
        same = all(np.array_equal(reference[v].values, result[v].values, equal_nan=True) for v in reference.data_vars)
        print(f"  {label:15s} {seconds:8.1f} s  {seconds / len(cases):6.2f} s/case  identical to --jobs 1: {same}")
    print(f"speed-up of 2 local worker processes over 1: {runs['--jobs 1'][0] / runs['--jobs 2'][0]:.2f}x")
    if args.dask:
        print(f"speed-up of 2 Dask workers over 1: {runs['dask 1 worker'][0] / runs['dask 2 workers'][0]:.2f}x")


if __name__ == "__main__":
    main()
