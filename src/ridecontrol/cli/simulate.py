"""``ridecontrol simulate``: one seakeeping run, open or closed loop."""

from __future__ import annotations

import math
from pathlib import Path

import click
import numpy as np

from ..constants import KNOT
from ..controller import load_controller
from ..errors import InputError, require_range
from ..io import save_figure, write_netcdf, write_text
from ..metrics.summary import motion_statistics
from ..metrics.tables import to_csv, to_markdown, to_text
from ..optimal.mpc_design import design_mpc
from ..optimal.mpc_file import load_any_controller
from ..plots.rao import plot_raos
from ..plots.timeseries import ACTUATOR_PANELS, MOTION_PANELS, plot_panels
from ..simulation.closedloop import LoopSettings
from ..simulation.frequency_domain import predicted_rms
from ..simulation.results import to_model_scale
from ..simulation.scenario import Scenario, design_coefficients
from ..study.controllers import DesignPoint, cached_controllers
from ..study.evaluation import ALLOCATORS, AllocatorChoice, run_controller
from ..vessel.vessel import load_vessel
from .options import resolve_sea_input, sea_options
from .report import metrics_rows

DEFAULT_CACHE = ".ridecontrol/controllers"


@click.command("simulate")
@sea_options
@click.option("--duration", type=float, default=3600.0, show_default=True, help="Record length [s].")
@click.option("--dt", type=float, default=0.01, show_default=True, help="Integration step [s].")
@click.option("--seed", type=int, default=1, show_default=True, help="Seed of the wave phases.")
@click.option("--controller", "controller_kind", type=click.Choice(("none", "pd", "pid", "mu", "mpc")), default=None,
              help="Ride control: none (default), PD/PID baseline, the μ controller or the MPC (designed for the "
                   "run's sea and speed; it decides the angles itself, so --allocator does not apply).")
@click.option("--controller-file", type=click.Path(dir_okay=False), default=None,
              help="Controller NetCDF (from `ridecontrol design`); without it one is designed and cached.")
@click.option("--allocator", "allocator_name", type=click.Choice(sorted(ALLOCATORS)), default="exact",
              show_default=True, help="Allocation rule: exact optimum, the paper's GA + pattern search, pinv.")
@click.option("--control-rate", type=float, default=20.0, show_default=True, help="Controller rate [Hz].")
@click.option("--sensor-noise", nargs=2, type=float, default=(0.0, 0.0), show_default=True,
              help="Std of heave [m] and pitch [deg] measurement noise.")
@click.option("--design-cache", type=click.Path(file_okay=False), default=DEFAULT_CACHE, show_default=True,
              help="Folder of designed controllers reused between runs.")
@click.option("--output", type=click.Path(dir_okay=False), default="run.nc", show_default=True,
              help="NetCDF result; figures and tables are written beside it.")
@click.option("--plot-window", type=float, default=120.0, show_default=True,
              help="Length of the time window shown in the time-history figures [s].")
@click.option("--progress/--no-progress", default=True, show_default=True)
def simulate(vessel_name, sea_state, hs, tp, spectrum, speed_kn, speed_ms, model_scale, duration, dt, seed,
             controller_kind, controller_file, allocator_name, control_rate, sensor_noise, design_cache, output,
             plot_window, progress) -> None:
    """Simulate the vessel in irregular head seas and print its motion statistics."""
    vessel = load_vessel(vessel_name)
    sea = resolve_sea_input(vessel, sea_state, hs, tp, speed_kn, speed_ms, model_scale)
    require_range("duration", duration, 0.0, None, low_inclusive=False, unit="s")
    require_range("dt", dt, 0.0, None, low_inclusive=False, unit="s")
    require_range("control_rate", control_rate, 0.0, None, low_inclusive=False, unit="Hz")
    scenario = Scenario(sea_state=sea.sea_state, speed=sea.speed, duration=sea.scale.time_to_full(duration),
                        seed=seed, spectrum=spectrum, dt=sea.scale.time_to_full(dt))
    settings = LoopSettings(control_dt=sea.scale.time_to_full(1.0 / control_rate), heave_noise=sensor_noise[0],
                            pitch_noise=math.radians(sensor_noise[1]), noise_seed=seed)
    if controller_kind == "mpc" and controller_file is None:
        controller = design_mpc(vessel, scenario.speed, scenario.sea_state, dt=scenario.dt, loop=settings)
    else:
        controller = _controller(vessel, scenario, controller_kind, controller_file, design_cache, progress)
    if controller is not None:
        settings.steps_per_control(scenario.dt)
    coeffs = design_coefficients(vessel, scenario)
    run = run_controller(vessel, scenario, controller, AllocatorChoice(ALLOCATORS[allocator_name]), settings,
                         coefficients=coeffs, show_progress=progress)
    result = run.dataset
    predicted = predicted_rms(vessel, scenario.wave_spectrum(), scenario.speed, coeffs) if controller is None else None
    stats = motion_statistics(result)
    headers, rows = metrics_rows(stats, predicted, sea.scale)
    scaled = to_model_scale(result, sea.scale.ratio)
    out = Path(output)
    write_netcdf(scaled, out)
    write_text(to_csv(headers, rows), out.with_name(out.stem + "_metrics.csv"))
    write_text(to_markdown(headers, rows), out.with_name(out.stem + "_metrics.md"))
    window = (0.0, min(duration, plot_window))
    label = "uncontrolled" if controller is None else controller.name
    title = _title(scenario, sea.scale)
    save_figure(plot_panels({label: scaled}, MOTION_PANELS, window=window, title=title),
                out.with_name(out.stem + "_motions.png"))
    if controller is not None:
        save_figure(plot_panels({label: scaled}, ACTUATOR_PANELS, window=window, title=title),
                    out.with_name(out.stem + "_actuators.png"))
    grid = np.linspace(*vessel.omega_range, 200)
    raos = {"frequency-dependent": vessel.raos(grid, scenario.speed),
            "constant coefficients": vessel.raos(grid, scenario.speed, coefficients=coeffs)}
    save_figure(plot_raos(raos, lwl=vessel.lwl, title=title), out.with_name(out.stem + "_rao.png"))
    click.echo(title + ("" if controller is None else f"; controller {controller.name}, allocator {allocator_name}"))
    click.echo(to_text(headers, rows))
    if controller is not None:
        click.echo(f"driving energy {float(result['driving_energy'][-1]) / 1e3:.4g} kJ; "
                   f"unreachable demands {result.attrs['unreachable_steps']} of {result.attrs['allocation_calls']}; "
                   f"simulation {run.wall_seconds:.2f} s (allocation {run.allocation_seconds:.2f} s)")
    if controller_kind == "mpc" and controller_file is None:
        solve = np.array(controller.solve_seconds) * 1e3
        click.echo(f"MPC QP solves: median {np.median(solve):.3f} ms, 99th percentile {np.percentile(solve, 99):.3f} ms")
    click.echo(f"wrote {out}")


def _controller(vessel, scenario: Scenario, kind: str | None, path: str | None, cache: str, progress: bool):
    """The controller of the run: from a file, designed (and cached), or None."""
    if path is not None:
        controller = load_any_controller(path)
        # A plain H-infinity design is accepted as "mu" (both come from ridecontrol design).
        if kind not in (None, controller.kind) and not (kind == "mu" and controller.kind == "hinf"):
            raise InputError("controller", f"--controller {kind} but {path} holds a {controller.kind!r} controller")
        return controller
    if kind in (None, "none"):
        return None
    point = DesignPoint(speed=scenario.speed, sea_state=scenario.sea_state)
    say = click.echo if progress else None
    files = cached_controllers(vessel, point, (kind,), cache, say=say)
    return load_controller(files[kind])


def _title(scenario: Scenario, scale) -> str:
    speed = scale.speed_to_model(scenario.speed)
    where = "full scale" if scale.is_full_scale else f"model scale 1:{scale.ratio:g}"
    return (f"Hs {scale.length_to_model(scenario.sea_state.hs):.3g} m, Tp {scale.time_to_model(scenario.sea_state.tp):.3g} s, "
            f"{scenario.spectrum}, {speed:.4g} m/s ({speed / KNOT:.3g} kn), {where}, seed {scenario.seed}")
