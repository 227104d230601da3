"""Benchmark: D–G–K on a published real-parametric robust-performance example.

The problem is MathWorks' Robust Control Toolbox example *Control of a
Spring-Mass-Damper System Using Mixed-Mu Synthesis* (``musyn`` with
``musynOptions('MixedMU','on')``), itself taken from D. Barros, S. Fekri and
M. Athans, "Robust mixed-mu synthesis performance for mass-spring system with
stiffness uncertainty", Mediterranean Control Conference, 2005. Numbers as published
in the example script:

* masses ``m1 = 1``, ``m2 = 2``; spring ``k2 = 1`` and damper ``b2 = 0.05`` from
  ``m2`` to the wall; spring ``k1`` and damper ``b1 = 0.05`` between the masses;
  states ``[z1, z2, ż1, ż2]``; control force ``f1`` on ``m1``, disturbance force
  ``f2`` on ``m2``, measured output ``z2``;
* ``k1 = ureal('k1', 2, 'Range', [1.2 2.8])``: a **real** parameter ``k1 = 2 + 0.8 δ``,
  ``δ ∈ [−1, 1]``;
* actuator delay (≤ 0.06 s) covered by the multiplicative unmodelled dynamics
  ``f1 = (1 + Δ W_unmod) u``, ``W_unmod = 2.6 s/(s + 40)``, Δ complex (``ultidyn``);
* weights ``W_n = 0.001`` (sensor noise), ``W_u = 10 (s + 10)/(s + 1000)`` (on ``u``),
  ``W_dist = 0.25/(s + 0.25)`` (``dist → f2``), ``W_p = 80 · 0.1/(s + 0.1)`` (on ``z2``);
* interconnection ``IC`` inputs ``[dist, noise, f1]``, outputs ``[W_p z2, W_u u,
  z2 + W_n noise]``, one measurement and one control, ``u = K y`` (positive feedback, as
  MATLAB's ``lft``).

What the published example states about its result (the MATLAB ``musyn`` runs; the
printed iteration logs are not in the stored copy of the page this script was written
from, so their exact μ values are **not** quoted here):

* complex μ-synthesis (k1 covered by a complex disc of radius 0.8): "mu_c exceeds 1
  so the controller Kc fails to robustly achieve the desired performance level";
* mixed-μ synthesis: "able to find a controller that achieves the desired performance
  and robustness objectives" (robust-performance μ < 1);
* worst-case gain (``wcgain`` of the closed loop over k1 ∈ [1.2, 2.8] and
  ‖Δ‖∞ ≤ 1): **0.88** for the mixed-μ controller Km, **2.2** for the complex-μ
  controller Kc ("2.5 times larger").

This script builds the same problem from those numbers, runs complex-cover D–K
(``musyn(..., real="complex-cover")``) and D–G–K (``real="mixed"``), and prints for each
controller: its order, the robust-performance μ upper (and lower) bound with k1 real
(mixed μ) and with k1 complex, and its worst-case gain — the peak over a grid of
k1 ∈ [1.2, 2.8] (``--k1-points``) of the largest singular value of the performance
channels maximised over Δ = e^{jθ} on the unit circle (``--theta-points``; for one
complex scalar the worst |Δ| ≤ 1 lies on the circle, by the maximum principle) on a
dense frequency grid — a lower estimate of ``wcgain``'s figure. The ratios to the
published 0.88 and 2.2 are printed. Wall times are of this shared 2-core machine.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/dgk_published.py [--json out/dgk_published.json]
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402

import control  # noqa: E402
import numpy as np  # noqa: E402

from ridecontrol.io import write_text  # noqa: E402
from ridecontrol.robust.freqresp import freqresp  # noqa: E402
from ridecontrol.robust.hinf import closed_loop_spectral_abscissa  # noqa: E402
from ridecontrol.robust.interconnect import closed_loop  # noqa: E402
from ridecontrol.robust.mu import mussv  # noqa: E402
from ridecontrol.robust.musyn import musyn  # noqa: E402

#: Published worst-case gains (``wcgain``) of the example's controllers.
PUBLISHED_WCGAIN = {"mixed": 0.88, "complex-cover": 2.2}
#: Mass–spring–damper numbers of the example.
M1, M2, K2, B1, B2, K1_NOM, K1_HALF_RANGE = 1.0, 2.0, 1.0, 0.05, 0.05, 2.0, 0.8
#: Structure: δ (k1, real scalar), Δ (unmodelled dynamics, complex scalar), performance 2×2.
BLOCKS = [[-1, 0], [1, 1], [2, 2]]
#: Design grid, rad/s.
GRID = np.logspace(-3, 3, 61)


def _tf_ss(num: list[float], den: list[float]) -> control.StateSpace:
    return control.ss(control.tf(num, den))


def mass_spring_damper(k1: float = K1_NOM) -> control.StateSpace:
    """The two-mass plant at stiffness ``k1``: inputs ``[f1, f2]``, output ``z2``.

    Parameters
    ----------
    k1 : float
        Stiffness between the masses.

    Returns
    -------
    control.StateSpace
        States ``[z1, z2, ż1, ż2]``.
    """
    A, v, e = _msd_matrices()
    return control.ss(A + k1 * np.outer(v, e), [[0, 0], [0, 0], [1 / M1, 0], [0, 1 / M2]], [[0, 1, 0, 0]], [[0, 0]])


def _msd_matrices() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A0`` (k1 = 0) and the rank-one k1 term ``v eᵀ``: ``A(k1) = A0 + k1 v eᵀ``."""
    A0 = np.array([[0.0, 0.0, 1.0, 0.0],
                   [0.0, 0.0, 0.0, 1.0],
                   [0.0, 0.0, -B1 / M1, B1 / M1],
                   [0.0, -K2 / M2, B1 / M2, -(B1 + B2) / M2]])
    v = np.array([0.0, 0.0, -1.0 / M1, 1.0 / M2])
    e = np.array([1.0, -1.0, 0.0, 0.0])
    return A0, v, e


def generalised_plant() -> control.StateSpace:
    """The example's interconnection with δ and Δ pulled out.

    Inputs ``[w_δ, w_Δ, dist, noise, u]``, outputs ``[z_δ, z_Δ, W_p z2, W_u u, y]`` with
    ``w_δ = δ z_δ`` (``k1 = 2 + 0.8 δ``), ``w_Δ = Δ z_Δ`` (``z_Δ = W_unmod u``, added to
    the force on m1) and ``y = z2 + 0.001 noise``; structure :data:`BLOCKS`.

    Returns
    -------
    control.StateSpace
        The generalised plant (``u = K y``).
    """
    A0, v, e = _msd_matrices()
    A = A0 + K1_NOM * np.outer(v, e)
    # Mechanical states x (4); inputs [w_d, f1, f2]; outputs [z_d = 0.8 e x, z2].
    mech = control.ss(A, np.column_stack([v, [0, 0, 1 / M1, 0], [0, 0, 0, 1 / M2]]),
                      np.vstack([K1_HALF_RANGE * e, [0, 1, 0, 0]]), np.zeros((2, 3)))
    wunmod = _tf_ss([2.6, 0.0], [1.0, 40.0])
    wu = _tf_ss([10.0, 100.0], [1.0, 1000.0])
    wdist = _tf_ss([0.25], [1.0, 0.25])
    wp = _tf_ss([8.0], [1.0, 0.1])
    # Signals: inputs [w_d, w_D, dist, noise, u]; blocks: mech, wunmod, wu, wdist, wp.
    sys = control.append(mech, wunmod, wu, wdist, wp)
    # sys inputs: [m.w_d, m.f1, m.f2, wunmod.in, wu.in, wdist.in, wp.in]
    # sys outputs: [m.z_d, m.z2, wunmod.out, wu.out, wdist.out, wp.out]
    n_in, n_out = 7, 6
    # External inputs mapped into sys inputs (Bext), and sys outputs fed back (Q).
    Bext = np.zeros((n_in, 5))
    Bext[0, 0] = 1.0          # w_d -> mech.w_d
    Bext[1, 1] = 1.0          # w_D -> f1 (multiplicative error on the applied force)
    Bext[1, 4] = 1.0          # u -> f1
    Bext[3, 4] = 1.0          # u -> W_unmod
    Bext[4, 4] = 1.0          # u -> W_u
    Bext[5, 2] = 1.0          # dist -> W_dist
    Q = np.zeros((n_in, n_out))
    Q[2, 4] = 1.0             # W_dist output -> f2
    Q[6, 1] = 1.0             # z2 -> W_p
    Cext = np.zeros((5, n_out))
    Dext = np.zeros((5, 5))
    Cext[0, 0] = 1.0          # z_d
    Cext[1, 2] = 1.0          # z_D = W_unmod u
    Cext[2, 5] = 1.0          # W_p z2
    Cext[3, 3] = 1.0          # W_u u
    Cext[4, 1] = 1.0          # y = z2 + 0.001 noise
    Dext[4, 3] = 0.001
    return _close(sys, Bext, Q, Cext, Dext)


def _close(sys: control.StateSpace, Bext: np.ndarray, Q: np.ndarray, Cext: np.ndarray,
           Dext: np.ndarray) -> control.StateSpace:
    """``u_sys = Bext w + Q y_sys`` closed around ``sys`` (whose D·Q loop must be nilpotent here: D_sys Q = 0)."""
    A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    loop = np.linalg.inv(np.eye(D.shape[0]) - D @ Q)
    # y_sys = C x + D u_sys, u_sys = Bext w + Q y_sys  =>  y_sys = loop (C x + D Bext w)
    Cy, Dy = loop @ C, loop @ D @ Bext
    Au = A + B @ Q @ Cy
    Bu = B @ (Bext + Q @ Dy)
    return control.ss(Au, Bu, Cext @ Cy, Cext @ Dy + Dext)


def worst_case_gain(K: control.StateSpace, k1_points: int, theta_points: int, omega: np.ndarray) -> float:
    """Peak σ̄ of the performance channels over k1 ∈ [1.2, 2.8], Δ = e^{jθ} and ``omega``.

    Parameters
    ----------
    K : control.StateSpace
        Controller (``u = K y``).
    k1_points, theta_points : int
        Grid sizes over the real parameter and the unit circle.
    omega : numpy.ndarray
        Frequencies, rad/s.

    Returns
    -------
    float
        The sampled worst-case gain (inf if some sampled loop is unstable).
    """
    P = generalised_plant()
    worst = 0.0
    for delta in np.linspace(-1.0, 1.0, k1_points):
        # Close the real channel at this δ: w_d = δ z_d.
        Pd = _close_channel(P, 0, 0, delta)
        N = closed_loop(Pd, K, 1, 1)
        if closed_loop_spectral_abscissa(N) >= 0.0:
            # The loop must also be stable for every |Δ| < 1; unstable already at Δ = 0.
            return float("inf")
        H = freqresp(N, omega)           # inputs [w_D, dist, noise], outputs [z_D, W_p z2, W_u u]
        for theta in np.linspace(0.0, 2 * np.pi, theta_points, endpoint=False):
            d = np.exp(1j * theta)
            m11 = H[:, 0, 0]
            m12, m21, m22 = H[:, 0:1, 1:], H[:, 1:, 0:1], H[:, 1:, 1:]
            den = 1.0 - d * m11
            if np.any(np.abs(den) < 1e-9):
                return float("inf")
            F = m22 + (d / den)[:, None, None] * (m21 @ m12)
            worst = max(worst, float(np.max(np.linalg.svd(F, compute_uv=False))))
    return worst


def _close_channel(P: control.StateSpace, i_in: int, i_out: int, delta: float) -> control.StateSpace:
    """``P`` with input ``i_in`` fed by ``δ`` × output ``i_out`` (that input and output removed)."""
    A, B, C, D = (np.asarray(M, dtype=float) for M in (P.A, P.B, P.C, P.D))
    if abs(D[i_out, i_in]) > 0:
        raise ValueError("the closed channel must have no feed-through")
    keep_in = [j for j in range(B.shape[1]) if j != i_in]
    keep_out = [j for j in range(C.shape[0]) if j != i_out]
    An = A + delta * np.outer(B[:, i_in], C[i_out])
    Bn = B[:, keep_in] + delta * np.outer(B[:, i_in], D[i_out, keep_in])
    Cn = C[keep_out] + delta * np.outer(D[keep_out, i_in], C[i_out])
    Dn = D[np.ix_(keep_out, keep_in)] + delta * np.outer(D[keep_out, i_in], D[i_out, keep_in])
    return control.ss(An, Bn, Cn, Dn)


def _rp_peaks(P: control.StateSpace, K: control.StateSpace, omega: np.ndarray) -> dict:
    """Robust-performance μ bounds of the closed loop: k1 real (mixed) and k1 complex."""
    N = freqresp(closed_loop(P, K, 1, 1), omega)
    mixed = mussv(N, BLOCKS)
    cplx = mussv(N, [[1, 0], [1, 1], [2, 2]])
    return {"rp_mixed_upper": float(np.max(mixed.upper)), "rp_mixed_lower": float(np.max(mixed.lower)),
            "rp_complex_upper": float(np.max(cplx.upper))}


def run(real: str, max_iter: int, args: argparse.Namespace) -> dict:
    """One synthesis and its analysis."""
    P = generalised_plant()
    t0 = time.perf_counter()
    res = musyn(P, 1, 1, BLOCKS, GRID, real=real, max_iter=max_iter)
    wall = time.perf_counter() - t0
    dense = np.logspace(-4, 4, args.dense_points)
    row = {"real": real, "order": int(res.K.nstates), "mu_musyn": float(res.mu), "wall_s": wall,
           "best_iteration": res.best_iteration,
           "history": [(h.iteration, h.mu_upper, h.mu_upper_complex, h.g_scaled, h.stable) for h in res.history]}
    row.update(_rp_peaks(P, res.K, dense))
    row["worst_case_gain"] = worst_case_gain(res.K, args.k1_points, args.theta_points, dense)
    row["published_worst_case_gain"] = PUBLISHED_WCGAIN[real]
    return row


def _print(row: dict) -> None:
    ratio = row["worst_case_gain"] / row["published_worst_case_gain"]
    print(f"  {row['real']:<14} order {row['order']:>3}  RP mixed mu {row['rp_mixed_upper']:.4f} "
          f"(lower {row['rp_mixed_lower']:.4f})  RP complex-cover mu {row['rp_complex_upper']:.4f}  "
          f"worst-case gain {row['worst_case_gain']:.4f} vs published {row['published_worst_case_gain']:.2f} "
          f"(ratio {ratio:.3f})  best iterate {row['best_iteration']}  [{row['wall_s']:.0f} s]", flush=True)
    for it, mu, mu_c, g, stable in row["history"]:
        print(f"      it {it}: mu {mu:.4f}  complex-cover {mu_c:.4f}{'  D-G' if g else ''}"
              f"{'' if stable else '  UNSTABLE'}")


def main() -> None:
    """Run both syntheses and print the comparison with the published figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default=None, help="write the rows as JSON here")
    parser.add_argument("--max-iter", type=int, default=10, help="K-steps of each synthesis")
    parser.add_argument("--k1-points", type=int, default=41)
    parser.add_argument("--theta-points", type=int, default=72)
    parser.add_argument("--dense-points", type=int, default=400)
    args = parser.parse_args()
    print("MathWorks mixed-mu example (Barros, Fekri & Athans 2005): two masses, k1 in [1.2, 2.8] real, "
          "unmodelled actuator dynamics complex")
    rows = []
    for real in ("complex-cover", "mixed"):
        row = run(real, args.max_iter, args)
        _print(row)
        rows.append(row)
    cc, dgk = rows
    print(f"  D-G-K / D-K RP mixed mu: {dgk['rp_mixed_upper'] / cc['rp_mixed_upper']:.3f}; "
          f"published: complex-mu RP > 1, mixed-mu RP < 1; ours {cc['rp_mixed_upper']:.3f} (complex cover, "
          f"its own measure {cc['rp_complex_upper']:.3f}) and {dgk['rp_mixed_upper']:.3f}")
    if args.json:
        write_text(json.dumps(rows, indent=1), args.json)


if __name__ == "__main__":
    main()
