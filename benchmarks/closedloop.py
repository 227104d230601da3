"""Benchmark: a 30-minute full-scale closed-loop run (issue 9 target: ≤ 5 s with the exact allocator).

Usage::

    .venv/bin/python benchmarks/closedloop.py [--duration 1800] [--no-ga] [--plant memory|constant]

The μ controller (and PD) for wpc86 at 41 kn, SSN 5 are designed once and cached
in ``.ridecontrol/controllers``. Prints, side by side, the wall time of the run,
the time inside the allocator, per-call cost, driving energy and RMS motions for
the exact allocator, the paper's GA + pattern search and the pseudo-inverse.
"""

from __future__ import annotations

import argparse
import logging
import math
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from ridecontrol.constants import KNOT  # noqa: E402
from ridecontrol.controller import load_controller  # noqa: E402
from ridecontrol.simulation.scenario import Scenario  # noqa: E402
from ridecontrol.study.controllers import DesignPoint, cached_controllers  # noqa: E402
from ridecontrol.study.evaluation import ALLOCATORS, AllocatorChoice, run_controller, summarise  # noqa: E402
from ridecontrol.vessel.vessel import load_vessel  # noqa: E402
from ridecontrol.waves import nato_sea_state  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=1800.0)
    parser.add_argument("--no-ga", action="store_true", help="skip the (slow) GA + pattern-search run")
    parser.add_argument("--cache", default=".ridecontrol/controllers")
    parser.add_argument("--plant", choices=("memory", "constant"), default="memory")
    args = parser.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")  # the design cache's messages
    vessel = load_vessel("wpc86")
    speed = 41.0 * KNOT
    point = DesignPoint(speed=speed, sea_state=nato_sea_state(5))
    mu = load_controller(cached_controllers(vessel, point, ("mu", "pd"), args.cache)["mu"])
    scenario = Scenario(nato_sea_state(5), speed, duration=args.duration, seed=1, dt=0.01)
    names = ["exact", "pinv"] + ([] if args.no_ga else ["ga"])
    print(f"wpc86, SSN 5, 41 kn, {args.duration:.0f} s at dt 0.01 s, μ controller at 20 Hz, {args.plant} plant")
    print(f"{'allocator':10s} {'wall s':>8s} {'alloc s':>8s} {'per call':>10s} {'energy kJ':>10s} "
          f"{'RMS heave m':>12s} {'RMS pitch deg':>14s}  target")
    for name in names:
        run = run_controller(vessel.at(scenario.speed), scenario, mu, AllocatorChoice(ALLOCATORS[name]),
                             plant=args.plant)
        s = summarise(run.dataset, 30.0)
        calls = run.dataset.attrs["allocation_calls"]
        per_call = run.allocation_seconds / calls
        target = ("<= 5 s: " + ("PASS" if run.wall_seconds <= 5 else "FAIL")) if name == "exact" else ""
        print(f"{name:10s} {run.wall_seconds:8.2f} {run.allocation_seconds:8.2f} "
              f"{per_call * 1e6:8.0f} µs {s['driving_energy'] / 1e3:10.1f} {s['rms_heave']:12.4f} "
              f"{math.degrees(s['rms_pitch']):14.4f}  {target}")


if __name__ == "__main__":
    main()
