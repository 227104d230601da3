"""Benchmark: the MPC ride controller's QP solve time per control step (issue 13 target: median ≤ 2 ms, 99th ≤ 10 ms).

Usage::

    .venv/bin/python benchmarks/mpc.py [--duration 600] [--seed 1] [--noise]

Flies the MPC (wpc86, 41 kn, SSN 5) through the closed-loop simulator and prints
the wall-clock and CPU-time percentiles of the warm-started QP solves, the
iteration counts and the run's limit check. The wall time includes any time
the process waits for a CPU: on a shared machine its tail measures the load;
the CPU time is the solver's own work.
"""

from __future__ import annotations

import argparse
import math
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from ridecontrol.constants import KNOT  # noqa: E402
from ridecontrol.design.mpc_design import design_mpc  # noqa: E402
from ridecontrol.simulation.closedloop import LoopSettings  # noqa: E402
from ridecontrol.simulation.scenario import Scenario  # noqa: E402
from ridecontrol.study.evaluation import ALLOCATORS, AllocatorChoice, run_controller, summarise  # noqa: E402
from ridecontrol.vessel.vessel import load_vessel  # noqa: E402
from ridecontrol.waves import nato_sea_state  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=600.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--noise", action="store_true", help="1 cm heave and 0.05° pitch sensor noise")
    args = parser.parse_args()
    vessel = load_vessel("wpc86")
    sea = nato_sea_state(5)
    speed = 41.0 * KNOT
    scenario = Scenario(sea, speed, duration=args.duration, seed=args.seed, dt=0.01)
    settings = LoopSettings(heave_noise=0.01 if args.noise else 0.0,
                            pitch_noise=math.radians(0.05) if args.noise else 0.0, noise_seed=args.seed)
    mpc = design_mpc(vessel, speed, sea, dt=scenario.dt, loop=settings)
    run = run_controller(vessel.at(scenario.speed), scenario, mpc, AllocatorChoice(ALLOCATORS["exact"]), settings)
    wall = np.array(mpc.solve_seconds) * 1e3
    cpu = np.array(mpc.solve_cpu_seconds) * 1e3
    summary = summarise(run.dataset, 30.0)
    print(f"MPC {mpc.name}: {len(wall)} QP solves, {mpc.problem.p.shape[0]} variables, "
          f"{mpc.problem.a.shape[0]} constraint rows, load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    for label, t in (("wall", wall), ("CPU", cpu)):
        print(f"  {label:4s} time per solve: median {np.median(t):.3f} ms, 99th percentile {np.percentile(t, 99):.3f} ms, "
              f"max {t.max():.3f} ms")
    print(f"  simulation {run.wall_seconds:.1f} s wall; limit violation {summary['limit_violation']:.3g} rad; "
          f"RMS pitch {math.degrees(summary['rms_pitch']):.4f} deg")


if __name__ == "__main__":
    main()
