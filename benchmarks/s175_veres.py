"""S175 (ShipX/VERES via the MSS toolbox): conventions, RAOs and STF terms against VERES's own data.

Prints, in one run:

1. the evidence for the conventions the import assumes (origin of the matrices,
   encounter vs wave frequencies, the point the RAOs refer to);
2. per stored speed, the worst heave and pitch RAO amplitude difference between
   ridecontrol's frequency-domain RAOs (``VesselAtSpeed.raos``, frequency-dependent
   path, built-in ``s175`` without foil damping) and VERES's motion RAOs (head
   seas), relative to each curve's peak (tolerance 3 %);
3. per stored speed, our STF forward-speed terms on VERES's zero-speed A, B
   against VERES's forward-speed A35, A53, A55, B35, B53, B55 (relative to each
   coefficient's peak), and the fingerprint of STF's transom terms in the rest.

Usage: ``python benchmarks/s175_veres.py [path/to/s175.mat]`` (default
``../shared/data/mss-vessels/s175.mat`` beside the repository).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ridecontrol.hydro.forward_speed import stf_radiation
from ridecontrol.hydro.mss_import import (FSD_HEAVE, FSD_PITCH, MssHeavePitch, find_in_ancestors, heave_pitch_from_mss,
                                          radiation_at_encounter, rao_errors, read_mss_vessel, stf_coupling_errors)
from ridecontrol.model.coefficients import motion_impedance
from ridecontrol.vessel.vessel import Vessel, load_vessel

ROOT = Path(__file__).resolve().parents[1]
MAT_RELATIVE = "shared/data/mss-vessels/s175.mat"
TOLERANCE = 0.03


def default_mat() -> Path:
    """``../shared/data/mss-vessels/s175.mat`` beside the repository (or beside a parent folder of it)."""
    found = find_in_ancestors(ROOT, MAT_RELATIVE)
    return found if found is not None else ROOT.parent / MAT_RELATIVE


def raos_from(data: MssHeavePitch, added: np.ndarray, damping: np.ndarray, excitation: np.ndarray,
              i: int) -> np.ndarray:
    """X = Z⁻¹ F at speed index i with given A, B (n, 2, 2) and F (n, 2) on the motion RAO frequencies."""
    we = data.motion_omega + data.motion_omega**2 * data.speeds[i] / data.g
    z = motion_impedance(we, data.inertia + added, damping, data.stiffness)
    return np.linalg.solve(z, excitation[..., None])[..., 0]


def print_conventions(vessel: object, data: MssHeavePitch) -> None:
    """Section 1: what the data say about their own conventions."""
    print("1. Conventions established from the data")
    print(f"   CG from MRB (MRB35 = -m x_G): x_G = {data.cg_forward_of_origin:+.4f} m from CO; "
          f"main.CG(1) = {float(vessel.main.CG[0]):+.4f} m; LCG from the AP = Lpp/2 + x_G = "
          f"{0.5 * float(vessel.main.Lpp) + data.cg_forward_of_origin:.3f} m (VERES .hyd: 84.953 m)")
    c55_cg = data.stiffness[1, 1]
    gml = c55_cg / (data.rho * data.g * data.inertia[0, 0] / data.rho)
    print(f"   C55 about the CG / (rho g nabla) = GM_L = {gml:.3f} m (main.GM_L = {float(vessel.main.GM_L):.3f} m)")
    a33 = data.added_mass[:, :, 0, 0]
    shift = np.max(np.abs(a33[-1] - a33[0])) / np.max(np.abs(a33[0]))
    print(f"   A33 on the 'freqs' grid changes by {100 * shift:.2f} % of its peak from 0 to {data.speeds[-1]:.2f} m/s: "
          "the grid is the ENCOUNTER frequency")
    w0, k0 = data.encounter_grid[0], data.encounter_grid[0] ** 2 / data.g
    z0 = data.stiffness - w0**2 * data.added_mass[0, 0] - 1j * w0 * data.damping[0, 0]
    f0 = np.interp(w0, data.wave_omega, data.excitation[0, :, 0].real) \
        + 1j * np.interp(w0, data.wave_omega, data.excitation[0, :, 0].imag)
    x_ref = ((f0 - z0[0, 0] - 1j * k0 * z0[0, 1]) / (1j * k0 * z0[0, 0])).real
    print(f"   wave phase reference from the long-wave heave force (F3 = Z33(1 + ik x_P) + ik Z35 at w = {w0:.3f}): "
          f"x_P = {x_ref:+.3f} m from the CG (CO would be {-data.cg_forward_of_origin:+.3f} m)")
    print("   RAO amplitude worst error (heave, pitch; % of peak) under each reading of the data:")
    _, a_we, b_we = radiation_at_encounter(data, data.motion_omega)
    for i in (0, data.speeds.size - 1):
        f = data.excitation[i]
        at_wave = [np.stack([np.interp(data.motion_omega, data.encounter_grid, m[i][:, k, j])
                             for k, j in ((0, 0), (0, 1), (1, 0), (1, 1))], -1).reshape(-1, 2, 2)
                   for m in (data.added_mass, data.damping)]
        moment_about_co = f.copy()
        moment_about_co[:, 1] = f[:, 1] - data.cg_forward_of_origin * f[:, 0]  # moment read as about CO
        cases = (("A, B at w_e; forces and motions about the CG (used)", a_we[i], b_we[i], f),
                 ("A, B at the wave frequency w instead", at_wave[0], at_wave[1], f),
                 ("pitch moment about CO instead of the CG", a_we[i], b_we[i], moment_about_co))
        for label, a, b, force in cases:
            err = rao_errors(raos_from(data, a, b, force, i), data.motion[i])
            print(f"     U = {data.speeds[i]:6.3f} m/s  {label:52s} {100 * err[0]:7.2f} {100 * err[1]:7.2f}")
    print("   (heave and pitch phasors: -conj(amp e^{i phase}); heave long-wave limit "
          f"{data.motion[0, 0, 0].real:+.4f}{data.motion[0, 0, 0].imag:+.4f}j, pitch/(ka) "
          f"{(data.motion[0, 0, 1] / (data.motion_omega[0] ** 2 / data.g)):.4f} -> +i: bow down on the up-slope)")


def print_raos(data: MssHeavePitch) -> list[tuple[float, float, float]]:
    """Section 2: ridecontrol's RAOs vs VERES's at every speed; returns (U, heave error, pitch error)."""
    base = load_vessel("s175")
    vessel = Vessel(base.name, base.hydro, include_foil_damping=False)
    print("\n2. Heave and pitch RAOs, ridecontrol (VesselAtSpeed.raos, frequency-dependent) vs VERES motionRAO, head seas")
    print("   | U [m/s] | U [kn] | heave worst [% of peak] | at w [rad/s] | pitch worst [% of peak] | at w [rad/s] "
          "| complex heave / pitch [% of peak] | local heave / pitch where amp >= 10 % of peak [%] |")
    print("   |---|---|---|---|---|---|---|---|")
    out = []
    for i, u in enumerate(data.speeds):
        r = vessel.at(float(u)).raos(data.motion_omega)
        ours = np.stack([r["heave_rao"].values, r["pitch_rao"].values], axis=1)
        ref = data.motion[i]
        err = rao_errors(ours, ref)
        where = np.argmax(np.abs(np.abs(ours) - np.abs(ref)), axis=0)
        cplx = np.max(np.abs(ours - ref), axis=0) / np.max(np.abs(ref), axis=0)
        big = np.abs(ref) >= 0.1 * np.max(np.abs(ref), axis=0)
        local = [np.max(np.abs(np.abs(ours[big[:, c], c]) / np.abs(ref[big[:, c], c]) - 1.0)) for c in (0, 1)]
        print(f"   | {u:.3f} | {u / 0.514444:.1f} | {100 * err[0]:.3f} | {data.motion_omega[where[0]]:.3f} "
              f"| {100 * err[1]:.3f} | {data.motion_omega[where[1]]:.3f} | {100 * cplx[0]:.3f} / {100 * cplx[1]:.3f} "
              f"| {100 * local[0]:.2f} / {100 * local[1]:.2f} |")
        out.append((float(u), float(err[0]), float(err[1])))
    worst = max(max(e[1], e[2]) for e in out)
    print(f"   worst over all speeds: {100 * worst:.3f} % (tolerance {100 * TOLERANCE:.0f} %): "
          f"{'PASS' if worst <= TOLERANCE else 'FAIL'}")
    return out


def print_stf(data: MssHeavePitch) -> None:
    """Section 3: STF (as implemented, no transom terms) vs VERES's forward-speed coefficients."""
    print("\n3. STF terms on VERES's zero-speed A, B vs VERES's forward-speed coefficients "
          "(max |difference| / max |VERES|, on VERES's encounter grid 0.105-3.14 rad/s)")
    names = ("A35", "A53", "A55", "B35", "B53", "B55")
    print("   | U [m/s] | " + " | ".join(names) + " | A33, B33 change with U (STF: none) | "
          "x = -(residual A53/A33), -(B53/B33) [m] |")
    print("   |---|" + "---|" * (len(names) + 2))
    band = (data.encounter_grid >= 0.3) & (data.encounter_grid <= 2.0)
    for i in range(1, data.speeds.size):
        u = float(data.speeds[i])
        errs = stf_coupling_errors(data, i)
        a, b = stf_radiation(data.added_mass[0], data.damping[0], data.encounter_grid, u)
        res_a, res_b = data.added_mass[i] - a, data.damping[i] - b
        d33 = (np.max(np.abs(res_a[:, 0, 0])) / np.max(np.abs(data.added_mass[i][:, 0, 0])),
               np.max(np.abs(res_b[:, 0, 0])) / np.max(np.abs(data.damping[i][:, 0, 0])))
        lever = (np.median(res_a[band, 1, 0] / res_a[band, 0, 0]), np.median(res_b[band, 1, 0] / res_b[band, 0, 0]))
        print(f"   | {u:.3f} | " + " | ".join(f"{100 * errs[n]:.2f} %" for n in names)
              + f" | {100 * d33[0]:.2f} %, {100 * d33[1]:.2f} % | {-lever[0]:.1f}, {-lever[1]:.1f} |")
    worst = max(max(stf_coupling_errors(data, i).values()) for i in range(1, data.speeds.size))
    print(f"   worst: {100 * worst:.2f} % of peak (tolerance {100 * TOLERANCE:.0f} %): "
          f"{'PASS' if worst <= TOLERANCE else 'FAIL'}")
    print("   The rest is STF's transom terms, which VERES includes and ridecontrol's STF omits: VERES's A33 and B33")
    print("   change with speed (STF without transom terms: they cannot), and the A53, B53 residuals are that change")
    print("   times -x of one section (last column): a section at the stern (the AP is at x = -84.95 m).")


def main(argv: list[str]) -> int:
    """Run the three sections on ``argv[0]`` (default :func:`default_mat`)."""
    path = Path(argv[0]) if argv else default_mat()
    vessel = read_mss_vessel(path)
    data = heave_pitch_from_mss(vessel, source=str(path))
    print(f"S175 from {path}: {data.speeds.size} speeds {np.round(data.speeds, 3).tolist()} m/s, "
          f"{data.encounter_grid.size} encounter and {data.motion_omega.size} wave frequencies; "
          f"dofs {FSD_HEAVE + 1}, {FSD_PITCH + 1} of 6\n")
    print_conventions(vessel, data)
    print_raos(data)
    print_stf(data)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
