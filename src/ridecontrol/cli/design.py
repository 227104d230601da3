"""``ridecontrol design``: μ-synthesis of the ride controller, or its PD/PID baselines.

Examples::

    ridecontrol design --vessel wpc86 --speed-kn 41 --sea-state 5 --output K.nc
    ridecontrol design --controller pd --speed-kn 41 --sea-state 5 --output K_pd.nc

Both build the same weighted generalised plant (docs/robust-design.md); ``mu``
runs D–K iteration on the uncertain plant, ``pd``/``pid`` tune the baseline on the
same weighted objective with the nominal model (docs/baselines.md). Every
controller file is checked against all 256 vertices of the parameter box.
"""

from __future__ import annotations

import time
from pathlib import Path

import click

from ..constants import knots_to_ms


def _echo(message: str) -> None:
    click.echo(message, err=True)


def _case(vessel_name: str, speed_kn: float | None, speed: float | None, sea_state: int, hs, tp, spectrum: str):
    """Load the vessel and build the design case (raises InputError on bad input)."""
    from .. import load_vessel
    from ..errors import InputError
    from ..robust.design import design_case
    from ..waves import nato_sea_state

    if speed is not None and speed_kn is not None:
        raise InputError("speed", "give either --speed (m/s) or --speed-kn, not both")
    u = speed if speed is not None else knots_to_ms(41.0 if speed_kn is None else speed_kn)
    sea = nato_sea_state(sea_state, hs=hs, tp=tp)
    vessel = load_vessel(vessel_name)
    return design_case(vessel, u, sea.hs, sea.tp, spectrum=spectrum, sea_state_number=sea.number)


def _save_mpc(case, out: Path) -> None:
    """``--controller mpc``: save the MPC design of the case (the matrices are built per run)."""
    from ..optimal.mpc_file import MpcDesign
    from ..waves import SeaState

    d = case.description
    sea = SeaState(hs=d["hs_m"], tp=d["tp_s"], number=d["sea_state"])
    design = MpcDesign(name=f"{d['vessel']}-{d['speed_ms']:.2f}ms-mpc", speed=d["speed_ms"], sea_state=sea)
    design.save(out)
    s = design.settings
    click.echo(f"controller: mpc, objective {s.objective}, horizon {s.horizon:g} s, blocks of {s.block} control steps, "
               f"command penalty {s.command_penalty:g}")


def _print_rms(case, K, authority) -> None:
    """Linear prediction of the RMS motion reduction and demand (output-disturbance model)."""
    from ..robust.design import closed_loop_rms

    if case.motion_density is None:
        return
    res = closed_loop_rms(case.coefficients, K, case.encounter_grid, case.motion_density)
    click.echo(f"  linear prediction: RMS heave {res['open'][0]:.3f} -> {res['closed'][0]:.3f} m "
               f"({100 * (1 - res['ratio'][0]):.1f} % less), RMS pitch {res['open'][1] * 57.2958:.3f} -> "
               f"{res['closed'][1] * 57.2958:.3f} deg ({100 * (1 - res['ratio'][1]):.1f} % less)")
    click.echo(f"  RMS demand: F_u {res['demand'][0] / 1e6:.3f} MN, M_u {res['demand'][1] / 1e6:.2f} MN m "
               f"(simultaneous authority box {authority.box_force / 1e6:.3f} MN, "
               f"{authority.box_moment / 1e6:.2f} MN m)")


@click.command("design")
@click.option("--vessel", "vessel_name", default="wpc86", show_default=True,
              help="Built-in vessel name or hydrodynamic NetCDF file.")
@click.option("--speed-kn", type=float, default=None, help="Forward speed [kn] (default 41).")
@click.option("--speed", type=float, default=None, help="Forward speed [m/s] (instead of --speed-kn).")
@click.option("--sea-state", type=int, default=5, show_default=True, help="NATO sea state number (3-7).")
@click.option("--hs", type=float, default=None, help="Significant wave height [m] (overrides the preset).")
@click.option("--tp", type=float, default=None, help="Modal period [s] (overrides the preset).")
@click.option("--spectrum", default="ittc", show_default=True, help="Wave spectrum: ittc or jonswap.")
@click.option("--controller", "kind", type=click.Choice(["mu", "pd", "pid", "mpc"]), default="mu", show_default=True,
              help="mu: D-K mu-synthesis; pd/pid: baseline tuned on the same weighted objective; mpc: the "
                   "constraint-aware MPC (its design point and tuning; built for each run's loop).")
@click.option("--uncertainty", type=float, default=0.2, show_default=True,
              help="Relative perturbation of A33..B55 (0.2 = +-20 %).")
@click.option("--performance-target", type=float, default=0.5, show_default=True,
              help="Residual motion fraction r of the performance weight Wp.")
@click.option("--authority-factor", type=float, default=1.5, show_default=True,
              help="Multiplier on the simultaneous force/moment authority in Wr.")
@click.option("--max-iter", type=int, default=3, show_default=True, help="Maximum D-K iterations.")
@click.option("--real", "real", type=click.Choice(["complex-cover", "mixed"]), default="complex-cover",
              show_default=True,
              help="mu only. complex-cover: D-K with the eight real coefficients covered by complex scalars; "
                   "mixed: D-G-K with them real (mixed-mu G scalings) and a low-frequency roll-off that keeps "
                   "the static gains below 10 % of C33/C55 (docs/mu-synthesis.md).")
@click.option("--objective", type=click.Choice(["motions", "bow-msi"]), default="motions",
              show_default=True,
              help="mu only. Performance channel: heave and pitch; the ISO 2631-1 motion-sickness weighted "
                   "vertical acceleration at --x-point; or both (docs/robust-design.md).")
@click.option("--x-point", type=float, default=None,
              help="Longitudinal position [m, forward of the CG] of the MSI channel (default: the bow).")
@click.option("--output", "-o", type=click.Path(dir_okay=False), required=True, help="Controller NetCDF file.")
@click.option("--plot/--no-plot", default=True, show_default=True, help="Write the mu plot beside the output.")
def design(vessel_name: str, speed_kn: float | None, speed: float | None, sea_state: int, hs: float | None,
           tp: float | None, spectrum: str, kind: str, uncertainty: float, performance_target: float,
           authority_factor: float, max_iter: int, real: str, objective: str, x_point: float | None, output: str,
           plot: bool) -> None:
    """Design the ride controller (mu-synthesis) or a PD/PID baseline and save it."""
    from ..io import output_set

    t0 = time.perf_counter()
    _check_design_options(uncertainty, performance_target, authority_factor, max_iter, hs, tp)
    if x_point is not None:  # the MSI point must lie on the hull, checked before any design work
        from .. import load_vessel
        from ..errors import require_range

        hull = load_vessel(vessel_name)
        require_range("x_point", x_point, hull.x_transom, hull.x_bow, unit="m")
    from .options import output_file_path

    out = output_file_path("output", output)
    png = out.with_name(out.stem + "_mu.png")
    with output_set(out.parent, [out, png]) as outputs:
        controller = _design(outputs, out, png, vessel_name, speed_kn, speed, sea_state, hs, tp, spectrum, kind,
                             uncertainty, performance_target, authority_factor, max_iter, real, objective, x_point,
                             plot)
    click.echo(f"saved {out}" + (f", {png}" if plot and controller is not None else ""))
    click.echo(f"wall time {time.perf_counter() - t0:.1f} s")


MAX_DK_ITERATIONS = 20
"""Most D–K iterations accepted by ``--max-iter``."""


def _check_design_options(uncertainty: float, performance_target: float, authority_factor: float, max_iter: int,
                          hs: float | None, tp: float | None) -> None:
    """The numeric options of ``design`` within their limits, before any work."""
    from ..errors import InputError, require_range

    require_range("uncertainty", uncertainty, 0.0, 1.0, high_inclusive=False)
    require_range("performance_target", performance_target, 0.0, 1.0, low_inclusive=False)
    require_range("authority_factor", authority_factor, 0.0, 10.0, low_inclusive=False)
    if not 1 <= max_iter <= MAX_DK_ITERATIONS:
        raise InputError("max_iter", f"{max_iter} is outside the allowed range [1, {MAX_DK_ITERATIONS}]")
    for name, value, unit in (("hs", hs, "m"), ("tp", tp, "s")):
        if value is not None:
            require_range(name, value, 0.0, None, low_inclusive=False, unit=unit)


def _design(outputs, out: Path, png: Path, vessel_name: str, speed_kn, speed, sea_state: int, hs, tp, spectrum: str,
            kind: str, uncertainty: float, performance_target: float, authority_factor: float, max_iter: int,
            real: str, objective: str, x_point: float | None, plot: bool):
    """Design the controller and write it (and its μ plot) into the staging folder of ``outputs``."""
    from ..robust.design import (default_rolloff, design_frequency_grid, design_mu_controller, mu_analysis,
                                 static_gain_check, vertex_check, weighted_generalised_plant)
    from ..uncertainty import uncertain_plant

    case = _case(vessel_name, speed_kn, speed, sea_state, hs, tp, spectrum)
    d = case.description
    _echo(f"design case: {d['vessel']} at {d['speed_ms']:.2f} m/s, Hs {d['hs_m']:.2f} m, Tp {d['tp_s']:.2f} s "
          f"({d['spectrum']}); coefficients at encounter frequency {d['design_encounter_omega_rad_s']:.3f} rad/s")
    factor = (authority_factor, authority_factor)
    if kind == "mpc":  # an MPC design file: its matrices are built per run
        _save_mpc(case, outputs.path(out))
        outputs.discard(png)
        return None
    if kind == "mu":
        if objective != "motions" and x_point is None:
            from .. import load_vessel

            x_point = float(load_vessel(vessel_name).x_bow)
        res = design_mu_controller(case, uncertainty=uncertainty, performance_target=performance_target,
                                   authority_factor=factor, max_iter=max_iter, real=real,
                                   rolloff=default_rolloff(case) if real == "mixed" else None,
                                   objective=objective, x_point=x_point,
                                   name=f"{d['vessel']}-{d['speed_ms']:.2f}ms-mu", progress=_echo)
        controller, mu, vertices, gp = res.controller, res.mu, res.vertices, res.generalised_plant
    else:
        from ..baseline import tune_baseline
        from ..controller import LinearController

        gp = weighted_generalised_plant(case, uncertainty=uncertainty, performance_target=performance_target,
                                        authority_factor=factor, progress=_echo)
        plant, weights = uncertain_plant(gp.box), gp.weights
        _echo(f"tuning {kind.upper()} on the weighted nominal objective")
        tuned = tune_baseline(gp, kind, name=f"{d['vessel']}-{d['speed_ms']:.2f}ms-{kind}")
        K_scaled = gp.scaled_controller(tuned.controller.system)
        grid = design_frequency_grid(case.coefficients, case.band)
        mu = mu_analysis(gp, K_scaled, grid)
        vertices = vertex_check(plant, tuned.controller.system)
        peaks = {k: float(mu[k].max()) for k in mu.data_vars}
        meta = {**tuned.controller.metadata, **d, "uncertainty": uncertainty, "weights": weights.parameters,
                "performance_scale": gp.performance_scale,
                "mu_peaks": peaks, "static_gain": static_gain_check(tuned.controller.system, case.coefficients),
                "vertex_check": {"n_vertices": len(vertices.vertices), "n_unstable": vertices.n_unstable,
                                 "worst_spectral_abscissa": vertices.worst}}
        controller = LinearController(tuned.controller.system, name=tuned.controller.name, kind=kind,
                                      metadata=meta)
        click.echo(f"{kind.upper()} gains: kp {meta['kp']}, kd {meta['kd']}, ki {meta['ki']}, tau {meta['tau_s']}")
    peaks = {k: float(mu[k].max()) for k in mu.data_vars}
    click.echo(f"controller: {controller.kind}, order {controller.order}")
    click.echo(f"  robust stability    mu peak: upper {peaks['rs_upper']:.4f}  lower {peaks['rs_lower']:.4f}  "
               f"(guaranteed stable up to +-{100 * uncertainty / max(peaks['rs_upper'], 1e-12):.0f} %)")
    click.echo(f"  nominal performance mu peak: upper {peaks['np_upper']:.4f}  lower {peaks['np_lower']:.4f}")
    click.echo(f"  robust performance  mu peak: upper {peaks['rp_upper']:.4f}  lower {peaks['rp_lower']:.4f}")
    click.echo(f"  vertex check: {len(vertices.vertices) - vertices.n_unstable}/{len(vertices.vertices)} vertices "
               f"stable (worst closed-loop max Re = {vertices.worst:.4g} 1/s)")
    static = controller.metadata["static_gain"]
    click.echo(f"  static stability: K(0) heave {100 * static['heave_fraction']:+.1f} % of C33, pitch "
               f"{100 * static['pitch_fraction']:+.1f} % of C55 (limit +-{100 * static['limit']:.0f} %: "
               f"{'passed' if static['passed'] else 'FAILED'})")
    _print_rms(case, controller.system, case.authority)
    controller.save(outputs.path(out))
    if plot:
        from ..io import save_figure
        from ..plots.mu import plot_mu

        title = f"{d['vessel']} {d['speed_ms']:.2f} m/s, Hs {d['hs_m']:.2f} m, Tp {d['tp_s']:.1f} s: {kind}"
        save_figure(plot_mu(mu, title=title, encounter_peak=d["encounter_peak_rad_s"]), outputs.path(png))
    else:  # an older run's plot must not sit beside a controller it does not show
        outputs.discard(png)
    return controller
