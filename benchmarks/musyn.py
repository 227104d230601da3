"""Benchmark: D–K μ-synthesis, ours vs dkpy, on the distillation column and on HIMAT.

Two problems, each run by both tools with the *same* state-space matrices, block
structure and design grid; ``--case`` picks one (default: both).

**Distillation column** (Skogestad & Postlethwaite, *Multivariable Feedback Control*,
2nd ed., 2005, §8.12, robust performance with input uncertainty):

* plant ``G(s) = 1/(75 s + 1) · [[87.8, −86.4], [108.2, −109.6]]``;
* input uncertainty ``G_p = G (I + W_I Δ_I)``, ``W_I(s) = (s + 0.2)/(0.5 s + 1)`` on
  each input, Δ_I = diag(δ1, δ2) complex;
* performance weight ``W_P(s) = (s/2 + 0.05)/s`` on each output, with the integrator
  moved to ``s = −1e-6`` as the book does (``0.5 (10 s + 1)/(10 s + 1e-5)``);
* generalised plant inputs ``[u_Δ (2), w (2), u (2)]``, outputs
  ``[y_Δ = W_I u (2), z = W_P (G (u + u_Δ) + w) (2), v = −G (u + u_Δ) − w (2)]``;
  block structure ``[[1, 1], [1, 1], [2, 2]]`` (two complex scalars and the 2×2
  performance block); design grid ``logspace(−3, 3, 61)``.

**HIMAT** (linearised longitudinal model of the HIMAT aircraft, Safonov, Laub &
Hartmann, IEEE TAC 26(1), 1981; the μ-synthesis example of Balas, Doyle, Glover,
Packard & Smith, *μ-Analysis and Synthesis Toolbox User's Guide*, MUSYN/MathWorks):

* states ``[u (ft/s), α (rad), q (rad/s), θ (rad)]``, inputs elevon and canard
  (rad), outputs α and θ in degrees (the 57.3 factors), D = 0. Numbers as published in
  the μ-Tools interconnection script ``mkhic.m`` (and, identical, ``mkhicn.m``),
  MUSYN Inc./The MathWorks 1991–2004, rev. 1.7.2.3::

      A = [[-0.0226, -36.6, -18.9, -32.1], [0, -1.9, 0.983, 0],
           [0.0123, -11.7, -2.63, 0], [0, 0, 1, 0]]
      B = [[0, 0], [-0.414, 0], [-77.8, 22.4], [0, 0]]
      C = [[0, 57.3, 0, 0], [0, 0, 0, 57.3]]

  Cross-check: the 6-state HIMAT of MATLAB's Robust Control Toolbox (Chiang &
  Safonov's ``hmatdemo``, the ``loopsyn`` example; 30 rad/s actuators added, outputs
  in rad) has the same aircraft A block to three digits (−0.02257, −36.62, −18.90,
  −32.09; −1.900, 0.9831; 0.01234, −2.632; 1) except that its M_α entry is +11.72, not
  −11.7, and its control columns differ (elevon −0.171/−31.6 against −0.414/−77.8,
  canard 22.40 against 22.4): the two are not the same model. The μ-Tools numbers
  are used, since they define the μ-Tools D–K example: the open loop is then stable
  (short period −2.23 ± 3.38j, ζ ≈ 0.55; phugoid −0.044 ± 0.209j, ζ ≈ 0.21; printed).
* interconnection (``mkhic.m``): inputs ``[pert (2); dist (2); control (2)]``, outputs
  ``[W_del·control; W_p·(G·(control + pert) + dist); G·(control + pert) + dist]``,
  ``W_del = (50 s + 5000)/(s + 10000)·I₂``, ``W_p = (0.5 s + 1.5)/(s + 0.03)·I₂``;
  blocks ``[[2, 2], [2, 2]]`` (the 2×2 full uncertainty and the 2×2 performance
  block, as in the guide's ``blk = [2,2;2,2]``); design grid ``logspace(−3, 3, 60)``,
  the grid of the toolbox's ``himat_dk.m`` (``OMEGA_DK``).

dkpy runs, on both, the configuration its documentation gives for the distillation
example (``DkIterFixedOrder``, SLICOT H∞, LMI μ bisection, 4th-order SLICOT D fits,
3 iterations) in its own virtual environment (``benchmarks/.venv-dkpy``, created with
``pip install dkpy`` if missing), in a subprocess that prints JSON; for HIMAT the
same settings are kept (one scalar D per full block, so 4th order is ample).
``musyn`` runs with its defaults. Both controllers are then re-analysed here with
:func:`ridecontrol.robust.mu.mussv` on a dense grid (400 points over 1e-4 … 1e4 rad/s for
the distillation column, 450 over 1e-4 … 1e5 for HIMAT, whose W_del pole is at 1e4),
and the closed-loop poles of both are checked. Before the D–K runs each tool's plain
H∞ synthesis on the unscaled interconnection is printed (same problem, so γ must agree).

BLAS threading is pinned to one thread for both runs (set below before numpy is
imported, inherited by the subprocess): on this 2-core machine multi-threaded
OpenBLAS makes each small SB10AD call ~15× slower, and dkpy's μ step is run with
``n_jobs=None`` (single process) for the same reason. Wall and CPU times of the
synthesis calls alone (imports excluded) are printed.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/musyn.py [--case {distillation,himat,all}]
        [--json out/musyn.json] [--skip-dkpy]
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
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import control  # noqa: E402
import numpy as np  # noqa: E402

from ridecontrol.io import write_text  # noqa: E402
from ridecontrol.robust.freqresp import freqresp  # noqa: E402
from ridecontrol.robust.hinf import closed_loop_spectral_abscissa, hinf_synthesis  # noqa: E402
from ridecontrol.robust.mu import mussv  # noqa: E402
from ridecontrol.robust.musyn import musyn  # noqa: E402

HERE = Path(__file__).resolve().parent
DKPY_VENV = HERE / ".venv-dkpy"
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


def himat_aircraft() -> control.StateSpace:
    """HIMAT longitudinal model as published in the μ-Tools ``mkhic.m`` (module docs).

    Returns
    -------
    control.StateSpace
        4 states ``[u, α, q, θ]``, inputs elevon and canard (rad), outputs α and θ (deg).
    """
    A = np.array([[-0.0226, -36.6, -18.9, -32.1],
                  [0.0, -1.9, 0.983, 0.0],
                  [0.0123, -11.7, -2.63, 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
    B = np.array([[0.0, 0.0], [-0.414, 0.0], [-77.8, 22.4], [0.0, 0.0]])
    C = np.array([[0.0, 57.3, 0.0, 0.0], [0.0, 0.0, 0.0, 57.3]])
    return control.StateSpace(A, B, C, np.zeros((2, 2)))


def himat_plant() -> control.StateSpace:
    """Generalised plant of the μ-Tools HIMAT robust-performance problem (``mkhic.m``).

    States: ``[x_G (4), x_Wdel (2), x_Wp (2)]``. ``W_del = (50 s + 5000)/(s + 10000)``
    realised as ``ẋ = −1e4 x + 1e4 u``, output ``−49.5 x + 50 u``;
    ``W_p = (0.5 s + 1.5)/(s + 0.03)`` as ``ẋ = −0.03 x + e``, output ``1.485 x + 0.5 e``.

    Returns
    -------
    control.StateSpace
        8 states, inputs ``[pert, dist, control]``, outputs
        ``[W_del control, W_p (G (control + pert) + dist), G (control + pert) + dist]`` (2 each).
    """
    G = himat_aircraft()
    Ag, Bg, Cg = (np.asarray(M, dtype=float) for M in (G.A, G.B, G.C))
    eye, z2, z42, z24 = np.eye(2), np.zeros((2, 2)), np.zeros((4, 2)), np.zeros((2, 4))
    A = np.block([[Ag, z42, z42], [z24, -1e4 * eye, z2], [Cg, z2, -0.03 * eye]])
    B = np.block([[Bg, z42, Bg], [z2, z2, 1e4 * eye], [z2, eye, z2]])
    C = np.block([[z24, -49.5 * eye, z2], [0.5 * Cg, z2, 1.485 * eye], [Cg, z2, z2]])
    D = np.block([[z2, z2, 50.0 * eye], [z2, 0.5 * eye, z2], [z2, eye, z2]])
    return control.StateSpace(A, B, C, D)


@dataclass(frozen=True)
class Case:
    """One benchmark problem, as both tools get it.

    Parameters
    ----------
    title : str
        Heading printed above the case's table.
    plant : control.StateSpace
        Generalised plant, inputs ``[w_Δ, w, u]``, outputs ``[z_Δ, z, y]``.
    blocks : list of list of int
        Block structure (uncertainty and performance blocks), MATLAB convention.
    design_grid, check_grid : numpy.ndarray
        Frequencies (rad/s) of the D–K iteration and of the dense re-analysis.
    grid_label : str
        How the design grid is printed.
    """

    title: str
    plant: control.StateSpace
    blocks: list
    design_grid: np.ndarray
    check_grid: np.ndarray
    grid_label: str


def make_cases() -> dict[str, Case]:
    """The two benchmark problems, keyed by their ``--case`` name.

    Returns
    -------
    dict of str to Case
        ``"distillation"`` and ``"himat"``.
    """
    return {
        "distillation": Case("S&P §8.12 distillation column, robust performance", distillation_plant(),
                             [[1, 1], [1, 1], [2, 2]], np.logspace(-3, 3, 61), np.logspace(-4, 4, 400),
                             "logspace(-3,3,61)"),
        "himat": Case("HIMAT (mu-Tools mkhic), robust performance", himat_plant(),
                      [[2, 2], [2, 2]], np.logspace(-3, 3, 60), np.logspace(-4, 5, 450),
                      "logspace(-3,3,60)"),
    }


DKPY_RUNNER = r"""
import json, sys, time
from importlib.metadata import version
import numpy as np, control, dkpy
data = json.load(sys.stdin)
P = control.StateSpace(*(np.array(data[k]) for k in ("A", "B", "C", "D")))
omega = np.array(data["omega"])
_, _, gamma_hinf, _ = dkpy.HinfSynSlicot().synthesize(P, 2, 2)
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
    "version": version("dkpy"), "gamma_hinf": float(gamma_hinf),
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


def run_dkpy(case: Case) -> dict:
    """dkpy's D–K on one case, in its own environment.

    Parameters
    ----------
    case : Case
        The problem (plant, blocks, design grid).

    Returns
    -------
    dict
        dkpy's JSON report: version, plain H∞ γ, μ, wall and CPU s, controller matrices.
    """
    python = ensure_dkpy_env()
    P = case.plant
    payload = {k: np.asarray(getattr(P, k), dtype=float).tolist() for k in ("A", "B", "C", "D")}
    payload.update(omega=case.design_grid.tolist(), blocks=case.blocks)
    out = subprocess.run([str(python), "-c", DKPY_RUNNER], input=json.dumps(payload), capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_ours(case: Case) -> dict:
    """Our plain H∞ synthesis and D–K (default settings) on one case.

    Parameters
    ----------
    case : Case
        The problem (plant, blocks, design grid).

    Returns
    -------
    dict
        The same fields as :func:`run_dkpy`, plus the D–K history.
    """
    gamma_hinf = hinf_synthesis(case.plant, 2, 2, gamma_tol=1e-4).gamma
    t0, c0 = time.perf_counter(), time.process_time()
    res = musyn(case.plant, 2, 2, case.blocks, case.design_grid)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {"gamma_hinf": gamma_hinf, "mu": res.mu, "mu_lower": res.mu_lower, "wall": wall, "cpu": cpu,
            "K": res.K, "iterations": len(res.history), "best_iteration": res.best_iteration,
            "history": [(h.iteration, h.gamma, h.mu_upper, h.mu_lower, h.controller_order) for h in res.history]}


def check_controller(case: Case, K: control.StateSpace) -> dict:
    """Closed-loop spectral abscissa and μ bounds of ``F_l(P, K)`` on the case's dense grid.

    Parameters
    ----------
    case : Case
        The problem (plant, blocks, dense grid).
    K : control.StateSpace
        Controller, ``u = K y``.

    Returns
    -------
    dict
        Controller order, max Re of the closed-loop poles, stability, dense μ bounds.
    """
    N = case.plant.lft(K, 2, 2)
    alpha = closed_loop_spectral_abscissa(N)
    mu = mussv(freqresp(N, case.check_grid), case.blocks)
    return {"order": int(K.nstates), "max_re": alpha, "stable": bool(alpha < 0.0),
            "mu_dense_upper": float(np.max(mu.upper)), "mu_dense_lower": float(np.max(mu.lower))}


def open_loop_modes(name: str) -> str:
    """The open-loop poles of the case's own plant (for HIMAT: the aircraft's modes).

    Parameters
    ----------
    name : str
        Case name.

    Returns
    -------
    str
        One line: poles with damping ratios.
    """
    G = himat_aircraft() if name == "himat" else None
    if G is None:
        return "open-loop plant poles: -1/75 (double)"
    poles = np.linalg.eigvals(np.asarray(G.A, dtype=float))
    poles = poles[np.argsort(-np.abs(poles))]
    parts = [f"{p.real:.4g}{p.imag:+.4g}j (zeta {-p.real / abs(p):.3f})" for p in poles if p.imag >= 0]
    return "open-loop aircraft poles (short period, phugoid): " + ", ".join(parts)


def run_case(name: str, case: Case, skip_dkpy: bool) -> dict:
    """Run both syntheses on one case and print its table.

    Parameters
    ----------
    name : str
        Case name (``--case``).
    case : Case
        The problem.
    skip_dkpy : bool
        Run only ridecontrol's ``musyn``.

    Returns
    -------
    dict
        Rows keyed by tool name.
    """
    rows = {}
    ours = run_ours(case)
    rows["ridecontrol.musyn"] = {**ours, **check_controller(case, ours["K"])}
    if not skip_dkpy:
        dk = run_dkpy(case)
        K = control.StateSpace(*(np.array(dk["K"][k]) for k in ("A", "B", "C", "D")))
        rows[f"dkpy {dk['version']}"] = {**dk, **check_controller(case, K)}

    print(f"\n== {name}: {case.title}, blocks {case.blocks}, design grid {case.grid_label}")
    print(open_loop_modes(name))
    print("plain H-inf gamma on the unscaled interconnection: "
          + ", ".join(f"{n} {r['gamma_hinf']:.5f}" for n, r in rows.items()))
    print(f"our D-K history (iteration, gamma, mu upper, mu lower, controller order): best = iteration "
          f"{ours['best_iteration']} of {ours['iterations']}")
    for h in ours["history"]:
        print("   %2d  %.4f  %.4f  %.4f  %2d" % h)
    header = (f"{'tool':<22} {'peak mu (own)':>13} {'mu upper dense':>14} {'mu lower dense':>14} "
              f"{'order':>5} {'wall s':>7} {'cpu s':>7} {'max Re(pole)':>13} {'stable':>6}")
    print(header)
    print("-" * len(header))
    for tool, r in rows.items():
        print(f"{tool:<22} {r['mu']:>13.4f} {r['mu_dense_upper']:>14.4f} {r['mu_dense_lower']:>14.4f} "
              f"{r['order']:>5d} {r['wall']:>7.2f} {r['cpu']:>7.2f} {r['max_re']:>13.3g} {str(r['stable']):>6}")
    if len(rows) == 2:
        a, b = rows.values()
        print(f"dkpy's own closed loop P.lft(K): max Re(pole) = {b['max_re_N']:.3g} "
              f"({'unstable: its mu figure does not certify anything' if b['max_re_N'] >= 0 else 'stable'})")
        print(f"speed-up (dkpy / ours): wall {b['wall'] / a['wall']:.1f}x, cpu {b['cpu'] / a['cpu']:.1f}x")
    return rows


def main(argv: list[str] | None = None) -> int:
    """Run both syntheses on the chosen cases and print the comparison tables.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status (0).
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", choices=("distillation", "himat", "all"), default="all",
                        help="which problem to run (default: both)")
    parser.add_argument("--json", type=Path, help="also write the figures to this JSON file")
    parser.add_argument("--skip-dkpy", action="store_true", help="run only ridecontrol's musyn")
    args = parser.parse_args(argv)

    cases = make_cases()
    names = list(cases) if args.case == "all" else [args.case]
    results = {name: run_case(name, cases[name], args.skip_dkpy) for name in names}
    if not args.skip_dkpy:
        print("\nsummary (dkpy / ours):")
        for name, rows in results.items():
            a, b = rows.values()
            print(f"  {name:<13} mu {a['mu']:.4f} vs {b['mu']:.4f}; wall {b['wall']:.2f}/{a['wall']:.2f} s = "
                  f"{b['wall'] / a['wall']:.1f}x, cpu {b['cpu']:.2f}/{a['cpu']:.2f} s = {b['cpu'] / a['cpu']:.1f}x")
    if args.json:
        clean = {c: {n: {k: v for k, v in r.items() if k != "K"} for n, r in rows.items()}
                 for c, rows in results.items()}
        write_text(json.dumps(clean, indent=2), args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
