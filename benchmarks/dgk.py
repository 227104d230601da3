"""Benchmark: D–G–K (real parameters as real) against complex-cover D–K on the WPC design.

Cases (wpc86 at 41 kn, NATO sea state 5, the CLI's default weights, including the
static control weight of docs/robust-design.md §3 unless ``--static-floor 1``):

1. ``--uncertainty 0.4`` (where the real parameters set the peak): complex-cover D–K
   and D–G–K;
2. ``--uncertainty 0.2`` (the default): complex-cover D–K, D–G–K on the same plant
   (``real="mixed"`` starts from the complex-cover iteration, so its RP mixed μ must not
   be above D–K's), D–G–K truncated to D–K's order if it is larger, and the tuned PD on
   the same weighted plant.

For each controller it prints the final mixed-μ analysis (RS, NP, RP upper bounds),
the controller order, the 256-vertex check and the zero-frequency heave/pitch gains
as fractions of C33/C55. Wall times are of this 2-core machine under whatever load it
carries (printed, not asserted).

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/dgk.py [--json out/dgk.json] [--case 0.4|0.2|all] [--static-floor 0.02]
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402

import control  # noqa: E402

from ridecontrol import load_vessel  # noqa: E402
from ridecontrol.constants import knots_to_ms  # noqa: E402
from ridecontrol.design.baseline_tuning import tune_baseline  # noqa: E402
from ridecontrol.design.case import design_case  # noqa: E402
from ridecontrol.design.heave_pitch_loop import vertex_check  # noqa: E402
from ridecontrol.design.mu_design import design_mu_controller, mu_analysis, mu_peaks  # noqa: E402
from ridecontrol.design.plant import design_frequency_grid, weighted_generalised_plant  # noqa: E402
from ridecontrol.design.static_gain import static_gain_check  # noqa: E402
from ridecontrol.design.weights import STATIC_FLOOR  # noqa: E402
from ridecontrol.io import write_text  # noqa: E402
from ridecontrol.uncertainty import uncertain_plant  # noqa: E402
from ridecontrol.waves import nato_sea_state  # noqa: E402


def _case():
    sea = nato_sea_state(5)
    return design_case(load_vessel("wpc86").at(knots_to_ms(41.0)), sea.hs, sea.tp, sea_state_number=5)


def _design(case, uncertainty: float, real: str, static_floor: float):
    return design_mu_controller(case, uncertainty=uncertainty, real=real, static_floor=static_floor,
                                max_iter=6 if real == "mixed" else 3)


def _mu_row(label: str, case, uncertainty: float, real: str, static_floor: float) -> tuple[dict, object]:
    t0 = time.perf_counter()
    res = _design(case, uncertainty, real, static_floor)
    return _row(label, res, uncertainty, time.perf_counter() - t0), res


def _table_row(label: str, uncertainty: float, peaks: dict, order: int, dk_order: int | None, vertices,
               static: dict, wall: float) -> dict:
    """One printed row: μ peaks, orders, vertex check, static gains and time."""
    return {"label": label, "uncertainty": uncertainty, "rs": peaks["rs_upper"], "np": peaks["np_upper"],
            "rp": peaks["rp_upper"], "rp_lower": peaks["rp_lower"], "order": order, "dk_order": dk_order,
            "unstable_vertices": vertices.n_unstable, "static": static, "wall_s": wall}


def _row(label: str, res, uncertainty: float, wall: float) -> dict:
    return _table_row(label, uncertainty, res.peaks(), res.controller.order,
                      res.controller.metadata["dk_controller_order"], res.vertices,
                      res.controller.metadata["static_gain"], wall)


def _analysed_row(label: str, gp, K: control.StateSpace, case, uncertainty: float, t0: float) -> dict:
    """A controller of the design case analysed like a designed one (μ, vertices, K(0))."""
    mu = mu_analysis(gp, gp.scaled_controller(K), design_frequency_grid(case.coefficients, case.band))
    return _table_row(label, uncertainty, mu_peaks(mu), int(K.nstates), None, vertex_check(uncertain_plant(gp.box), K),
                      static_gain_check(K, case.coefficients), time.perf_counter() - t0)


def _at_order(label: str, res, order: int, case, uncertainty: float) -> dict:
    """The design's controller balanced-truncated to ``order`` and re-analysed (μ, vertices, K(0))."""
    t0 = time.perf_counter()
    K = control.balred(res.controller.system, order, method="truncate")
    return _analysed_row(label, res.generalised_plant, K, case, uncertainty, t0)


def _pd_row(case, uncertainty: float, static_floor: float) -> dict:
    t0 = time.perf_counter()
    gp = weighted_generalised_plant(case, uncertainty=uncertainty, static_floor=static_floor)
    tuned = tune_baseline(gp, "pd", name="pd")
    return _analysed_row("tuned PD", gp, tuned.controller.system, case, uncertainty, t0)


def _print(row: dict) -> None:
    st = row["static"]
    print(f"  {row['label']:<34} RS {row['rs']:.4f}  NP {row['np']:.4f}  RP {row['rp']:.4f} "
          f"(lower {row['rp_lower']:.4f})  order {row['order']}"
          + (f" (from {row['dk_order']})" if row["dk_order"] else "")
          + f"  vertices unstable {row['unstable_vertices']}/256  K(0): heave {100 * st['heave_fraction']:+.1f} % C33, "
          f"pitch {100 * st['pitch_fraction']:+.1f} % C55  [{row['wall_s']:.0f} s]", flush=True)


def main() -> None:
    """Run the cases and print (optionally save) the comparison."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default=None, help="write the rows as JSON here")
    parser.add_argument("--case", default="all", choices=["0.4", "0.2", "all"])
    parser.add_argument("--static-floor", type=float, default=STATIC_FLOOR,
                        help="floor of the static control weight (1: the historical design without it)")
    args = parser.parse_args()
    case, floor = _case(), args.static_floor
    rows: list[dict] = []
    if args.case in ("0.4", "all"):
        print("wpc86, 41 kn, SSN 5, uncertainty +-40 %:")
        cc, _ = _mu_row("complex-cover D-K", case, 0.4, "complex-cover", floor)
        dgk, _ = _mu_row("D-G-K (mixed)", case, 0.4, "mixed", floor)
        for row in (cc, dgk):
            _print(row)
        rows += [cc, dgk]
        print(f"  D-G-K lowers the RP mixed mu by {100 * (1 - dgk['rp'] / cc['rp']):.1f} % (must show >= 5 %)")
    if args.case in ("0.2", "all"):
        print("wpc86, 41 kn, SSN 5, uncertainty +-20 %:")
        cc, _ = _mu_row("complex-cover D-K", case, 0.2, "complex-cover", floor)
        dgk, res = _mu_row("D-G-K (mixed)", case, 0.2, "mixed", floor)
        same = [] if dgk["order"] <= cc["order"] else [
            _at_order(f"  same, truncated to order {cc['order']}", res, cc["order"], case, 0.2)]
        pd = _pd_row(case, 0.2, floor)
        for row in (cc, dgk, *same, pd):
            _print(row)
        rows += [cc, dgk, *same, pd]
        print(f"  D-G-K / D-K RP mixed mu: {dgk['rp'] / cc['rp']:.4f} (must be <= 1); "
              f"D-G-K / tuned PD: {dgk['rp'] / pd['rp']:.4f} (must be < 1)")
    if args.json:
        write_text(json.dumps(rows, indent=1), args.json)


if __name__ == "__main__":
    main()
