"""Benchmark: closed-loop stability of the study controllers on the plant that is flown (issue 9 item 4).

Usage::

    .venv/bin/python benchmarks/memory_stability.py [--cache .ridecontrol/controllers] [--vertices 256]

For the μ, PD and budget-matched PD controllers designed at SSN 5 for 28.14 and
41 kn (the studies' controllers, cached as the studies cache them), prints the
largest closed-loop pole real part of the linear loop (no saturation) on the
fluid-memory plant at every speed of the data, and the worst over the vertices
of the ±20 % box at the design speed (each vertex a memory plant refitted on the
hull data with A_kj(ω), B_kj(ω) scaled by 1 ± 0.2). Then the same μ design made
on the paper's literal constant-coefficient LFT (A55(ω_e) with its STF
U²/ω_e² A33 term, hydrostatic C): its largest pole on the memory plant.
"""

from __future__ import annotations

import argparse
import logging
import os
import time

import numpy as np

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from ridecontrol.constants import KNOT  # noqa: E402
from ridecontrol.controller import load_controller  # noqa: E402
from ridecontrol.design.case import design_case  # noqa: E402
from ridecontrol.design.mu_design import design_mu_controller  # noqa: E402
from ridecontrol.robust.interconnect import closed_loop_matrix  # noqa: E402
from ridecontrol.vessel.plant import LinearPlant  # noqa: E402
from ridecontrol.simulation.scenario import Scenario, design_coefficients, memory_plant  # noqa: E402
from ridecontrol.study.controllers import DesignPoint, cached_controllers  # noqa: E402
from ridecontrol.uncertainty.lft import parameter_box  # noqa: E402
from ridecontrol.vessel.vessel import load_vessel  # noqa: E402
from ridecontrol.waves import nato_sea_state  # noqa: E402


def worst_pole(plant: LinearPlant, system) -> float:
    """Largest real part of the closed-loop poles of plant + controller (heave, pitch measured)."""
    c_y = np.zeros((2, plant.n_states))
    c_y[0, 2] = c_y[1, 3] = 1.0
    return float(np.max(np.linalg.eigvals(closed_loop_matrix(plant.a, plant.b_control, c_y, system)).real))


def vertex_plants(vessel, speed: float, n_vertices: int):
    """Memory plants at the first ``n_vertices`` vertices of the ±20 % box (scales of the hull data)."""
    nominal = design_coefficients(vessel.at(speed), Scenario(nato_sea_state(5), speed))
    box = parameter_box(nominal, 0.2)
    for delta in box.vertices()[:n_vertices]:
        true = box.coefficients(delta)
        yield memory_plant(vessel.at(speed), true.added_mass / nominal.added_mass, true.damping / nominal.damping)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", default=".ridecontrol/controllers")
    parser.add_argument("--vertices", type=int, default=256)
    args = parser.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")  # the design cache's messages
    vessel = load_vessel("wpc86")
    speeds = [float(u) for u in vessel.hydro["forward_speed"].values if u > 0]
    nominal_plants = {u: memory_plant(vessel.at(u)) for u in speeds}
    print(f"{'controller':28s} " + " ".join(f"{u:>8.2f}" for u in speeds) + f" {'vertices':>9s} {'worst':>9s}")
    for kn in (28.14, 41.0):
        speed = kn * KNOT
        point = DesignPoint(speed=speed, sea_state=nato_sea_state(5))
        files = cached_controllers(vessel, point, ("mu", "pd", "pd-rms"), args.cache)
        t0 = time.perf_counter()
        plants = list(vertex_plants(vessel, speed, args.vertices))
        fit_seconds = time.perf_counter() - t0
        for kind in ("mu", "pd", "pd-rms"):
            system = load_controller(files[kind]).system
            at_speeds = [worst_pole(nominal_plants[u], system) for u in speeds]
            vertices = [worst_pole(p, system) for p in plants]
            n_stable = sum(v < 0 for v in vertices)
            print(f"{kind + f' ({kn:g} kn design)':28s} " + " ".join(f"{v:8.4f}" for v in at_speeds)
                  + f" {n_stable:4d}/{len(vertices):<4d} {max(vertices):9.4f}")
        print(f"  ({len(plants)} vertex plants refitted in {fit_seconds:.1f} s)")
    print("μ designed on the paper's literal constant-coefficient LFT (no static-stiffness split), 41 kn:")
    case = design_case(vessel.at(41.0 * KNOT), 3.25, 9.7, sea_state_number=5, static_stiffness=False)
    paper = design_mu_controller(case, name="paper-lft-mu").controller.system
    print(f"  largest closed-loop pole on the constant plant it was designed on: "
          f"{worst_pole(LinearPlant.from_coefficients(case.coefficients), paper):+.4f} 1/s; on the memory plant: "
          f"{worst_pole(memory_plant(vessel.at(41.0 * KNOT)), paper):+.4f} 1/s")


if __name__ == "__main__":
    main()
