"""``ridecontrol demo``: the main job — design, the paper's case, the comparison table, the figures."""

from __future__ import annotations

import time
from pathlib import Path

import click

from ..constants import KNOT
from ..controller import load_controller
from ..io import save_figure, write_netcdf, write_text
from ..metrics.tables import to_csv, to_markdown, to_text
from ..plots.timeseries import ACTUATOR_PANELS, MOTION_PANELS, plot_panels
from ..simulation.closedloop import LoopSettings
from ..simulation.scenario import Scenario
from ..optimal.mpc_file import load_any_controller
from ..optimal.qp import ClarabelSolver
from ..study.attainable import comparison_tables, limits_for_runs
from ..study.controllers import DesignPoint, cached_controllers
from ..study.evaluation import ALLOCATORS, AllocatorChoice
from ..study.paper_case import RunSpec, compare
from ..study.tables import comparison_rows
from ..vessel.particulars import WPC86_DESIGN_SPEED_KN
from ..vessel.vessel import load_vessel
from ..waves.spectra import nato_sea_state


@click.command("demo")
@click.option("--vessel", "vessel_name", default="wpc86", show_default=True)
@click.option("--outdir", type=click.Path(file_okay=False), default="demo", show_default=True)
@click.option("--duration", type=float, default=1800.0, show_default=True, help="Record length [s] (full scale).")
@click.option("--seed", type=int, default=1, show_default=True, help="Seed of the waves (and of the GA).")
@click.option("--ga/--no-ga", default=True, show_default=True,
              help="Also fly the μ controller with the paper's GA + pattern-search allocator.")
@click.option("--design-cache", type=click.Path(file_okay=False), default=".ridecontrol/controllers",
              show_default=True, help="Designed controllers are cached here and reused.")
@click.option("--plot-window", nargs=2, type=float, default=(100.0, 200.0), show_default=True,
              help="Time window of the figures [s].")
def demo(vessel_name, outdir, duration, seed, ga, design_cache, plot_window) -> None:
    """The paper's case on the default vessel: SSN 5, head seas, 41 kn; μ vs PD vs uncontrolled."""
    t0 = time.perf_counter()
    out = Path(outdir)
    vessel = load_vessel(vessel_name)
    speed = min(WPC86_DESIGN_SPEED_KN * KNOT, vessel.speed_range[1])
    sea = nato_sea_state(5)
    point = DesignPoint(speed=speed, sea_state=sea)
    click.echo(f"vessel {vessel.name}: SSN 5 (Hs {sea.hs} m, Tp {sea.tp} s), head seas, {speed / KNOT:.1f} kn "
               f"({speed:.2f} m/s full scale, model {speed / 22**0.5:.3f} m/s at 1:22)")
    files = cached_controllers(vessel, point, ("mu", "pd", "pd-rms", "mpc"), design_cache, say=click.echo)
    mu, pd, pd_rms = (load_controller(files[k]) for k in ("mu", "pd", "pd-rms"))
    click.echo(design_summary(mu.metadata))
    scenario = Scenario(sea, speed, duration=duration, seed=seed, dt=0.01)
    exact = AllocatorChoice(ALLOCATORS["exact"])
    specs = [RunSpec("none", None, exact), RunSpec("pd", pd, exact), RunSpec("pd-rms", pd_rms, exact),
             RunSpec("mu", mu, exact), RunSpec("mpc", load_any_controller(files["mpc"]), exact)]
    if ga:
        specs.append(RunSpec("mu+ga", mu, AllocatorChoice(ALLOCATORS["ga"], (("seed", seed),))))
    settings = LoopSettings()
    result = compare(vessel, scenario, specs, settings, say=click.echo)
    headers, rows = comparison_rows(result.summary, runs=tuple(s.label for s in specs if s.label != "mu+ga"))
    write_netcdf(result.summary, out / "paper_case_summary.nc")
    write_text(to_csv(headers, rows), out / "paper_case.csv")
    write_text(to_markdown(headers, rows), out / "paper_case.md")
    for label, run in result.runs.items():
        write_netcdf(run.dataset, out / "runs" / f"{label.replace('+', '_')}.nc")
    motion_runs = {k: result.runs[k].dataset for k in ("none", "pd", "pd-rms", "mu")}
    title = f"wpc86, SSN 5, {speed / KNOT:.0f} kn, head seas, seed {seed}"
    save_figure(plot_panels(motion_runs, MOTION_PANELS, window=tuple(plot_window), title=title),
                out / "fig10_motions.png")
    save_figure(plot_panels({k: result.runs[k].dataset for k in ("pd", "pd-rms", "mu")}, ACTUATOR_PANELS,
                            window=tuple(plot_window), title=title), out / "fig11_actuators.png")
    click.echo("")
    click.echo(f"Paper's case, {duration:.0f} s record (statistics after {result.summary.attrs['start_time']:.0f} s):")
    click.echo(to_text(headers, rows))
    click.echo("pd: tuned on the μ design's weighted H∞ objective; pd-rms: tuned for the least RMS motion in this "
               "sea with the μ controller's RMS actuator demand as budget.")
    click.echo(limits_summary(result.summary))
    if ga:
        click.echo(allocator_summary(result))
    attainable = limits_for_runs(vessel, scenario, {k: v for k, v in result.runs.items() if k != "mu+ga"},
                                 ClarabelSolver(), settings=settings, start_time=result.summary.attrs["start_time"])
    for table_title, table_headers, table_rows in comparison_tables(attainable):
        click.echo(table_title)
        click.echo(to_text(table_headers, table_rows))
    write_text(to_markdown(*comparison_tables(attainable)[0][1:]), out / "paper_case_attainable.md")
    click.echo(f"wrote {out}/paper_case.md, paper_case.csv, fig10_motions.png, fig11_actuators.png, runs/*.nc "
               f"({time.perf_counter() - t0:.0f} s)")


def design_summary(metadata: dict) -> str:
    """Margins of the μ design from the controller's metadata."""
    peaks = metadata.get("mu_peaks", {})
    vertices = metadata.get("vertex_check", {})
    lines = ["μ design (D–K, best iterate): peak μ upper / lower"]
    for key, label in (("rs", "robust stability (8 real δ, ±20 %)"), ("np", "nominal performance"),
                       ("rp", "robust performance")):
        if f"{key}_upper" in peaks:
            lines.append(f"  {label:38s} {peaks[f'{key}_upper']:.3f} / {peaks.get(f'{key}_lower', float('nan')):.3f}")
    if vertices:
        lines.append(f"  vertices of the ±20 % box stable: {vertices['n_vertices'] - vertices['n_unstable']}"
                     f"/{vertices['n_vertices']}")
    return "\n".join(lines)


def limits_summary(summary) -> str:
    """Largest angle, rate and limit excess of the controlled runs."""
    import math

    parts = []
    for run in summary["run"].values:
        if run == "none":
            continue
        s = summary.sel(run=run)
        parts.append(f"  {run}: max |fin| {math.degrees(float(s['max_fin_angle'])):.2f}°, "
                     f"max tab {math.degrees(float(s['max_tab_angle'])):.2f}°, "
                     f"max |fin rate| {math.degrees(float(s['max_fin_rate'])):.2f}°/s, "
                     f"limit excess {math.degrees(float(s['limit_violation'])):.2g}°")
    return "actuator use (limits ±15° fin/flap, 0–15° tab, 13.5°/s):\n" + "\n".join(parts)


def allocator_summary(result) -> str:
    """Exact vs GA + pattern search: closed-loop RMS difference, energy and time."""
    s = result.summary
    rows = []
    for metric, label in (("rms_heave", "RMS heave"), ("rms_pitch", "RMS pitch"), ("msi_bow", "bow MSI")):
        a, b = float(s[metric].sel(run="mu")), float(s[metric].sel(run="mu+ga"))
        rows.append(f"{label} {100 * (b - a) / a:+.2f} %")
    ex, gen = result.runs["mu"], result.runs["mu+ga"]
    calls = ex.dataset.attrs["allocation_calls"]
    return ("allocators, μ controller — GA+PS vs exact: " + ", ".join(rows) + "\n"
            f"  driving energy exact {float(s['driving_energy'].sel(run='mu')) / 1e3:.1f} kJ, "
            f"GA+PS {float(s['driving_energy'].sel(run='mu+ga')) / 1e3:.1f} kJ; "
            f"time per call exact {1e6 * ex.allocation_seconds / calls:.0f} µs, "
            f"GA+PS {1e3 * gen.allocation_seconds / calls:.2f} ms; "
            f"run time exact {ex.wall_seconds:.1f} s, GA+PS {gen.wall_seconds:.1f} s")


__all__ = ["allocator_summary", "demo", "design_summary", "limits_summary"]
