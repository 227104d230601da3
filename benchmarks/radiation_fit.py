"""Benchmark: the fluid-memory radiation fit of every coupling at every speed (issue 9 "Fit" figures).

Usage::

    .venv/bin/python benchmarks/radiation_fit.py [--vessel wpc86] [--plots docs/img]

For each speed in the data and each coupling 33, 35, 53, 55 it prints the
memory order, the max error of A and of B over the data's encounter range (% of
that coefficient's peak; target ≤ 3 %), the largest pole real part (stable < 0),
the passivity margin of the diagonal couplings (min B_fit / peak, ≥ 0), the
constant terms (A∞, B∞, c) and the relative L2 error of the retardation
function over 0–30 s: the fit's impulse response against
K(t) = (2/π)∫(B(ω) − B∞) cos ωt dω of the data over the data band, and (in
brackets) the same band-limited transform of the fit, which isolates the
data's truncation. Then the damping ratio of every mode of the uncontrolled
fluid-memory plant per speed, with the share of the mode in the heave/pitch
states. ``--plots`` writes one figure per speed (A and B of each coupling, data
and fit).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from ridecontrol.simulation.scenario import memory_plant
from ridecontrol.vessel.radiation import COUPLINGS, coupling_label, passivity_margin, relative_errors
from ridecontrol.vessel.vessel import load_vessel


def retardation_errors(fit, omega: np.ndarray, damping: np.ndarray) -> tuple[float, float]:
    """Relative L2 errors of K(t) on 0–30 s: fit impulse response vs data transform, and band-limited fit vs data."""
    t = np.linspace(0.0, 30.0, 601)
    cos = np.cos(np.outer(t, omega))
    k_data = (2 / np.pi) * np.trapezoid((damping - fit.damping_inf)[None, :] * cos, omega, axis=1)
    b_fit = fit.coefficients(omega)[1] - fit.damping_inf
    k_band = (2 / np.pi) * np.trapezoid(b_fit[None, :] * cos, omega, axis=1)
    norm = np.linalg.norm(k_data)
    return (float(np.linalg.norm(fit.retardation(t) - k_data) / norm),
            float(np.linalg.norm(k_band - k_data) / norm))


def print_fits(vessel) -> float:
    """One line per speed and coupling; returns the worst A/B error [fraction of the peak]."""
    print(f"{'U m/s':>6s} {'kj':>3s} {'order':>5s} {'err A %':>8s} {'err B %':>8s} {'max Re p':>9s} "
          f"{'passive':>8s} {'A_inf':>10s} {'B_inf':>10s} {'c':>10s} {'K L2 % (band)':>14s}")
    worst = 0.0
    for speed in vessel.hydro["forward_speed"].values:
        we, added, damping = vessel.at(float(speed)).radiation_data()
        t0 = time.perf_counter()
        model = vessel.at(float(speed)).radiation_model
        for (k, j), fit in zip(COUPLINGS, model.fits):
            err_a, err_b = relative_errors(fit, we, added[:, k, j], damping[:, k, j])
            worst = max(worst, err_a, err_b)
            passive = f"{passivity_margin(fit, we):8.1e}" if k == j else f"{'-':>8s}"
            l2, l2_band = retardation_errors(fit, we, damping[:, k, j])
            print(f"{speed:6.2f} {coupling_label(k, j):>3s} {fit.order:5d} {100 * err_a:8.2f} {100 * err_b:8.2f} "
                  f"{fit.poles.real.max():9.3f} {passive} {fit.added_mass_inf:10.3e} {fit.damping_inf:10.3e} "
                  f"{fit.stiffness:10.3e} {100 * l2:6.1f} ({100 * l2_band:4.1f})")
        print(f"{'':6s} fit (or cache read) {time.perf_counter() - t0:.2f} s, {model.n_states} memory states")
    return worst


def print_modes(vessel) -> float:
    """Damping ratio of every oscillatory mode of the uncontrolled plant; returns the lowest of the motion modes.

    The weight of a mode in the motions is the peak of its term in the heave/pitch response to the wave force,
    |residue| / |Re λ|, relative to the largest static response |H(0)|: memory-only modes weigh ≈ 0.
    """
    print("modes of the uncontrolled fluid-memory plant: |λ| rad/s / ζ / weight in the heave-pitch response")
    lowest = 1.0
    for speed in vessel.hydro["forward_speed"].values:
        plant = memory_plant(vessel.at(float(speed)))
        lam, vecs = np.linalg.eig(plant.a)
        left = np.linalg.inv(vecs)
        c = np.eye(plant.n_states)[2:4]
        static = np.abs(np.linalg.solve(-plant.a, plant.b_wave)[2:4]).max()
        items = []
        for i in np.flatnonzero(lam.imag > 1e-9):
            residue = np.outer(c @ vecs[:, i], left[i] @ plant.b_wave)
            weight = np.abs(residue).max() / abs(lam[i].real) / static
            items.append((abs(lam[i]), -lam[i].real / abs(lam[i]), weight))
        items.sort()
        lowest = min([lowest] + [z for _, z, w in items if w > 0.05])
        print(f"  {speed:6.2f} m/s: " + ", ".join(f"{w:.2f}/{z:.3f}/{m:.2f}" for w, z, m in items))
    return lowest


def plot_fits(vessel, folder: Path) -> None:
    """One PNG per speed: A and B of each coupling, data (dots) and fit (line, extended beyond the data)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    for speed in vessel.hydro["forward_speed"].values:
        we, added, damping = vessel.at(float(speed)).radiation_data()
        model = vessel.at(float(speed)).radiation_model
        w = np.geomspace(we.min() / 3, we.max() * 3, 400)
        a_fit, b_fit = model.coefficients(w)
        fig, axes = plt.subplots(2, 4, figsize=(14, 6), sharex=True)
        for col, (k, j) in enumerate(COUPLINGS):
            for row, (data, fit, name) in enumerate(((added, a_fit, "A"), (damping, b_fit, "B"))):
                ax = axes[row, col]
                ax.plot(we, data[:, k, j], "o", ms=3, label="data")
                ax.plot(w, fit[:, k, j], "-", label=f"fit (order {model.fit_of(k, j).order})")
                ax.set_xscale("log")
                ax.set_title(f"{name}{coupling_label(k, j)}")
                ax.grid(True, alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("encounter frequency [rad/s]")
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(f"{vessel.name}: radiation fit at U = {speed:.2f} m/s ({speed / 0.514444:.1f} kn)")
        fig.tight_layout()
        path = folder / f"fluid-memory-fit-{speed / 0.514444:.0f}kn.png"
        fig.savefig(path, dpi=80)
        plt.close(fig)
        print(f"wrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vessel", default="wpc86")
    parser.add_argument("--plots", default=None, help="folder for one fit figure per speed")
    args = parser.parse_args()
    vessel = load_vessel(args.vessel)
    worst = print_fits(vessel)
    print(f"worst A/B error {100 * worst:.2f} % of the peak (target <= 3 %): {'PASS' if worst <= 0.03 else 'FAIL'}")
    lowest = print_modes(vessel)
    print(f"lowest damping ratio of a mode with weight > 0.05 in the motions: {lowest:.3f}")
    if args.plots:
        plot_fits(vessel, Path(args.plots))


if __name__ == "__main__":
    main()
