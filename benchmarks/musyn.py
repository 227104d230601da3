"""Benchmark: D–K μ-synthesis on Skogestad & Postlethwaite's distillation column, ours vs dkpy.

Problem (Skogestad & Postlethwaite, *Multivariable Feedback Control*, 2nd ed., 2005,
§8.12, robust performance of the distillation column with input uncertainty):

* plant ``G(s) = 1/(75 s + 1) · [[87.8, −86.4], [108.2, −109.6]]``;
* input uncertainty ``G_p = G (I + W_I Δ_I)``, ``W_I(s) = (s + 0.2)/(0.5 s + 1)`` on
  each input, Δ_I = diag(δ1, δ2) complex;
* performance weight ``W_P(s) = (s/2 + 0.05)/s`` on each output, with the integrator
  moved to ``s = −1e-6`` as the book does (``0.5 (10 s + 1)/(10 s + 1e-5)``);
* generalised plant inputs ``[u_Δ (2), w (2), u (2)]``, outputs
  ``[y_Δ = W_I u (2), z = W_P (G (u + u_Δ) + w) (2), v = −G (u + u_Δ) − w (2)]``;
  block structure ``[[1, 1], [1, 1], [2, 2]]`` (two complex scalars and the 2×2
  performance block).

Both tools get the *same* state-space matrices and the same design grid
(``logspace(−3, 3, 61)``). dkpy runs its documented example configuration for this
problem (``DkIterFixedOrder``, SLICOT H∞, LMI μ bisection, 4th-order SLICOT D fits,
3 iterations) in its own virtual environment (``benchmarks/.venv-dkpy``, created with
``pip install dkpy`` if missing), in a subprocess that prints JSON. Both controllers
are then re-analysed here with :func:`ridecontrol.robust.mussv` on a dense grid
(400 points over 1e-4 … 1e4 rad/s), and the closed-loop poles of both are checked.

BLAS threading is pinned to one thread for both runs (set below before numpy is
imported, inherited by the subprocess): on this 2-core machine multi-threaded
OpenBLAS makes each small SB10AD call ~15× slower, and dkpy's μ step is run with
``n_jobs=None`` (single process) for the same reason. Wall and CPU times of the
synthesis calls alone (imports excluded) are printed.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/musyn.py [--json out/musyn.json] [--skip-dkpy]
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import control  # noqa: E402
import numpy as np  # noqa: E402

from ridecontrol.io import write_text  # noqa: E402
from ridecontrol.robust.freqresp import freqresp  # noqa: E402
from ridecontrol.robust.hinf import closed_loop_spectral_abscissa  # noqa: E402
from ridecontrol.robust.musyn import musyn  # noqa: E402
from ridecontrol.robust.mussv import mussv  # noqa: E402

HERE = Path(__file__).resolve().parent
DKPY_VENV = HERE / ".venv-dkpy"
BLOCKS = [[1, 1], [1, 1], [2, 2]]
DESIGN_GRID = np.logspace(-3, 3, 61)
CHECK_GRID = np.logspace(-4, 4, 400)
WP_POLE = 1e-6  # the book's W_P = 0.5 (10 s + 1)/(10 s + 1e-5): integrator moved to s = -1e-6


def distillation_plant(wp_pole: float = WP_POLE) -> control.StateSpace:
    """Generalised plant of the S&P §8.12 distillation robust-performance problem.

    States: ``[x_G (2), x_WI (2), x_WP (2)]``. ``G = G0/(75 s + 1)`` realised as
    ``ẋ_G = (−x_G + u + u_Δ)/75``, output ``G0 x_G``; ``W_I = 2 − 3.6/(s + 2)``;
    ``W_P = 0.5 + (0.05 − 0.5 p)/(s + p)`` with ``p = wp_pole``.

    Parameters
    ----------
    wp_pole : float
        Where the performance weight's integrator is moved to (rad/s, > 0).

    Returns
    -------
    control.StateSpace
        6 states, inputs ``[u_Δ, w, u]``, outputs ``[y_Δ, z, v]`` (2 each).
    """
    G0 = np.array([[87.8, -86.4], [108.2, -109.6]])
    eye, zero = np.eye(2), np.zeros((2, 2))
    A = np.block([[-eye / 75.0, zero, zero], [zero, -2.0 * eye, zero], [G0, zero, -wp_pole * eye]])
    B = np.block([[eye / 75.0, zero, eye / 75.0], [zero, zero, eye], [zero, eye, zero]])
    C = np.block([[zero, -3.6 * eye, zero], [0.5 * G0, zero, (0.05 - 0.5 * wp_pole) * eye], [-G0, zero, zero]])
    D = np.block([[zero, zero, 2.0 * eye], [zero, 0.5 * eye, zero], [zero, -eye, zero]])
    return control.StateSpace(A, B, C, D)


DKPY_RUNNER = r"""
import json, sys, time
from importlib.metadata import version
import numpy as np, control, dkpy
data = json.load(sys.stdin)
P = control.StateSpace(*(np.array(data[k]) for k in ("A", "B", "C", "D")))
omega = np.array(data["omega"])
dk = dkpy.DkIterFixedOrder(
    controller_synthesis=dkpy.HinfSynSlicot(),
    structured_singular_value=dkpy.SsvLmiBisection(n_jobs=None),
    d_scale_fit=dkpy.DScaleFitSlicot(),
    n_iterations=3,
    fit_order=4,
)
t0, c0 = time.perf_counter(), time.process_time()
K, N, mu, _, _ = dk.synthesize(P, 2, 2, omega, np.array(data["blocks"]))
wall, cpu = time.perf_counter() - t0, time.process_time() - c0
print(json.dumps({
    "version": version("dkpy"),
    "mu": float(mu), "wall": wall, "cpu": cpu,
    "K": {k: np.asarray(getattr(K, k), dtype=float).tolist() for k in ("A", "B", "C", "D")},
    "max_re_N": float(np.max(np.linalg.eigvals(np.asarray(N.A)).real)),
}))
"""


def ensure_dkpy_env() -> Path:
    """Create ``benchmarks/.venv-dkpy`` with dkpy installed, if missing; return its python."""
    python = DKPY_VENV / "bin" / "python"
    if python.exists():
        probe = subprocess.run([str(python), "-c", "import dkpy"], capture_output=True)
        if probe.returncode == 0:
            return python
    print(f"creating {DKPY_VENV} and installing dkpy (one-off) ...", file=sys.stderr)
    subprocess.run([sys.executable, "-m", "venv", str(DKPY_VENV)], check=True)
    subprocess.run([str(python), "-m", "pip", "install", "-q", "dkpy"], check=True)
    return python


def run_dkpy(P: control.StateSpace) -> dict:
    """dkpy's D–K on ``P`` in its own environment; returns its JSON report."""
    python = ensure_dkpy_env()
    payload = {k: np.asarray(getattr(P, k), dtype=float).tolist() for k in ("A", "B", "C", "D")}
    payload.update(omega=DESIGN_GRID.tolist(), blocks=BLOCKS)
    out = subprocess.run([str(python), "-c", DKPY_RUNNER], input=json.dumps(payload), capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_ours(P: control.StateSpace) -> dict:
    """Our D–K on ``P`` (default settings); returns the same fields as :func:`run_dkpy`."""
    t0, c0 = time.perf_counter(), time.process_time()
    res = musyn(P, 2, 2, BLOCKS, DESIGN_GRID)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {"mu": res.mu, "mu_lower": res.mu_lower, "wall": wall, "cpu": cpu, "K": res.K,
            "iterations": len(res.history), "best_iteration": res.best_iteration,
            "history": [(h.iteration, h.gamma, h.mu_upper, h.mu_lower, h.controller_order) for h in res.history]}


def check_controller(P: control.StateSpace, K: control.StateSpace) -> dict:
    """Closed-loop spectral abscissa and μ bounds of ``F_l(P, K)`` on the dense grid."""
    N = P.lft(K, 2, 2)
    alpha = closed_loop_spectral_abscissa(N)
    mu = mussv(freqresp(N, CHECK_GRID), BLOCKS)
    return {"order": int(K.nstates), "max_re": alpha, "stable": bool(alpha < 0.0),
            "mu_dense_upper": float(np.max(mu.upper)), "mu_dense_lower": float(np.max(mu.lower))}


def main(argv: list[str] | None = None) -> int:
    """Run both syntheses and print the comparison table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="also write the figures to this JSON file")
    parser.add_argument("--skip-dkpy", action="store_true", help="run only ridecontrol's musyn")
    args = parser.parse_args(argv)

    P = distillation_plant()
    rows = {}
    ours = run_ours(P)
    rows["ridecontrol.musyn"] = {**ours, **check_controller(P, ours["K"])}
    if not args.skip_dkpy:
        dk = run_dkpy(P)
        K = control.StateSpace(*(np.array(dk["K"][k]) for k in ("A", "B", "C", "D")))
        rows[f"dkpy {dk['version']}"] = {**dk, **check_controller(P, K)}

    print("S&P §8.12 distillation column, robust performance, blocks [[1,1],[1,1],[2,2]], "
          "design grid logspace(-3,3,61)")
    print(f"our D-K history (iteration, gamma, mu upper, mu lower, controller order): best = iteration "
          f"{ours['best_iteration']} of {ours['iterations']}")
    for h in ours["history"]:
        print("   %2d  %.4f  %.4f  %.4f  %2d" % h)
    header = (f"{'tool':<22} {'peak mu (own)':>13} {'mu upper dense':>14} {'mu lower dense':>14} "
              f"{'order':>5} {'wall s':>7} {'cpu s':>7} {'max Re(pole)':>13} {'stable':>6}")
    print(header)
    print("-" * len(header))
    for name, r in rows.items():
        print(f"{name:<22} {r['mu']:>13.4f} {r['mu_dense_upper']:>14.4f} {r['mu_dense_lower']:>14.4f} "
              f"{r['order']:>5d} {r['wall']:>7.2f} {r['cpu']:>7.2f} {r['max_re']:>13.3g} {str(r['stable']):>6}")
    if len(rows) == 2:
        a, b = rows.values()
        print(f"dkpy's own closed loop P.lft(K): max Re(pole) = {b['max_re_N']:.3g} "
              f"({'unstable: its mu figure does not certify anything' if b['max_re_N'] >= 0 else 'stable'})")
        print(f"speed-up (dkpy / ours): wall {b['wall'] / a['wall']:.1f}x, cpu {b['cpu'] / a['cpu']:.1f}x")
    if args.json:
        clean = {n: {k: v for k, v in r.items() if k not in ("K",)} for n, r in rows.items()}
        write_text(json.dumps(clean, indent=2), args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
