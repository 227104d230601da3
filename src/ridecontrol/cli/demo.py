"""``ridecontrol demo``: the main job — design, the paper's case, the comparison table, the figures."""

from __future__ import annotations

import time
from pathlib import Path

import click

from ..constants import KNOT
from ..controller import load_controller
from ..errors import InputError, require_range
from ..io import check_output_location, output_set, save_figure, write_netcdf, write_text
from ..metrics.tables import to_csv, to_markdown, to_text
from ..plots.timeseries import ACTUATOR_PANELS, MOTION_PANELS, plot_panels
from ..report import write_report
from ..simulation.closedloop import LoopSettings
from ..simulation.plant import PLANT_KINDS
from ..simulation.scenario import Scenario
from ..optimal.mpc_file import load_any_controller
from ..optimal.qp import ClarabelSolver
from ..study.attainable import comparison_tables, limits_for_runs
from ..study.controllers import DesignPoint, cached_controllers
from ..study.evaluation import ALLOCATORS, AllocatorChoice
from ..study.paper_case import RunSpec, compare
from ..study.tables import comparison_rows
from ..model.particulars import WPC86_DESIGN_SPEED_KN
from ..vessel.vessel import load_vessel
from ..scaling import FroudeScale
from ..waves.spectra import nato_sea_state
from .options import check_duration, check_seed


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
@click.option("--plant", "plant_kind", type=click.Choice(PLANT_KINDS), default="memory", show_default=True,
              help="Time-domain plant: memory (Cummins, frequency-dependent) or constant (paper eq. 5).")
@click.option("--limit/--no-limit", default=False, show_default=True,
              help="Also solve the clairvoyant limits and print each controller's share of the attainable "
                   "reduction (a few CPU minutes per objective on a 30-minute record; docs/limit-mpc.md).")
def demo(vessel_name, outdir, duration, seed, ga, design_cache, plot_window, plant_kind, limit) -> None:
    """The paper's case on the default vessel: SSN 5, head seas, 41 kn; μ vs PD vs uncontrolled."""
    t0 = time.perf_counter()
    out = Path(outdir)
    vessel = load_vessel(vessel_name)
    speed = min(WPC86_DESIGN_SPEED_KN * KNOT, vessel.speed_range[1])
    sea = nato_sea_state(5)
    _check_demo_options(duration, seed, plot_window, sea.tp)
    check_output_location(design_cache, field="design_cache")
    labels = ("none", "pd", "pd-rms", "mu", "mpc") + (("mu+ga",) if ga else ())
    files = demo_files(out, labels)
    with output_set(out, files, field="outdir") as outputs:
        point = DesignPoint(speed=speed, sea_state=sea)
        click.echo(f"vessel {vessel.name}: SSN 5 (Hs {sea.hs} m, Tp {sea.tp} s), head seas, {speed / KNOT:.1f} kn "
                   f"({speed:.2f} m/s full scale, model {speed / 22**0.5:.3f} m/s at 1:22)")
        cached = cached_controllers(vessel, point, ("mu", "pd", "pd-rms", "mpc"), design_cache, say=click.echo)
        mu, pd, pd_rms = (load_controller(cached[k]) for k in ("mu", "pd", "pd-rms"))
        click.echo(design_summary(mu.metadata))
        scenario = Scenario(sea, speed, duration=duration, seed=seed, dt=0.01)
        exact = AllocatorChoice(ALLOCATORS["exact"])
        specs = [RunSpec("none", None, exact), RunSpec("pd", pd, exact), RunSpec("pd-rms", pd_rms, exact),
                 RunSpec("mu", mu, exact), RunSpec("mpc", load_any_controller(cached["mpc"]), exact)]
        if ga:
            specs.append(RunSpec("mu+ga", mu, AllocatorChoice(ALLOCATORS["ga"], (("seed", seed),))))
        settings = LoopSettings()
        result = compare(vessel, scenario, specs, settings, say=click.echo, plant=plant_kind)
        headers, rows = comparison_rows(result.summary, runs=tuple(s.label for s in specs if s.label != "mu+ga"))
        write_netcdf(result.summary, outputs.path(out / "paper_case_summary.nc"))
        write_text(to_csv(headers, rows), outputs.path(out / "paper_case.csv"))
        write_text(to_markdown(headers, rows), outputs.path(out / "paper_case.md"))
        for label, run in result.runs.items():
            write_netcdf(run.dataset, outputs.path(_run_file(out, label)))
        motion_runs = {k: result.runs[k].dataset for k in ("none", "pd", "pd-rms", "mu")}
        title = f"{vessel.name}, SSN 5, {speed / KNOT:.0f} kn, head seas, seed {seed}, {plant_kind} plant"
        save_figure(plot_panels(motion_runs, MOTION_PANELS, window=tuple(plot_window), title=title),
                    outputs.path(out / "fig10_motions.png"))
        save_figure(plot_panels({k: result.runs[k].dataset for k in ("pd", "pd-rms", "mu")}, ACTUATOR_PANELS,
                                window=tuple(plot_window), title=title), outputs.path(out / "fig11_actuators.png"))
        if not ga:  # an older --ga run's record must not outlive its set
            outputs.discard(_run_file(out, "mu+ga"))
        attainable = out / "paper_case_attainable.md"
        if limit:  # the clairvoyant limits add a few CPU minutes per objective on a 30-minute record
            _attainable(vessel, scenario, result, settings, outputs.path(attainable))
        else:
            outputs.discard(attainable)
    click.echo("")
    click.echo(f"Paper's case on the {plant_kind} plant, {duration:.0f} s record "
               f"(statistics after {result.summary.attrs['start_time']:.0f} s):")
    click.echo(to_text(headers, rows))
    click.echo("pd: tuned on the μ design's weighted H∞ objective; pd-rms: tuned for the least RMS motion in this "
               "sea with the μ controller's RMS actuator demand as budget.")
    click.echo(limits_summary(result.summary))
    if ga:
        click.echo(allocator_summary(result))
    click.echo(f"wrote {out}/paper_case.md, paper_case.csv, fig10_motions.png, fig11_actuators.png, runs/*.nc "
               f"({time.perf_counter() - t0:.0f} s)")
    report_file, _ = write_report(out, out / "report.html", design_cache=design_cache,
                                  command=f"ridecontrol demo --outdir {outdir} --duration {duration:g} --seed {seed}")
    click.echo(f"wrote {report_file} (open it in a browser; `ridecontrol report {out}` writes it again)")


def _attainable(vessel, scenario: Scenario, result, settings: LoopSettings, path: Path) -> None:
    """Print and write each controller's share of the attainable reduction (docs/limit-mpc.md)."""
    attainable = limits_for_runs(vessel, scenario, {k: v for k, v in result.runs.items() if k != "mu+ga"},
                                 ClarabelSolver(), settings=settings, start_time=result.summary.attrs["start_time"])
    tables = comparison_tables(attainable)
    for table_title, table_headers, table_rows in tables:
        click.echo(table_title)
        click.echo(to_text(table_headers, table_rows))
    write_text(to_markdown(*tables[0][1:]), path)


def _run_file(out: Path, label: str) -> Path:
    return out / "runs" / f"{label.replace('+', '_')}.nc"


def demo_files(out: Path, labels: tuple[str, ...]) -> list[Path]:
    """The files of one demo run in ``out`` (tables, summary, figures, one record per run label).

    Parameters
    ----------
    out : pathlib.Path
        Output folder.
    labels : tuple of str
        Run labels.

    Returns
    -------
    list of pathlib.Path
        The paths.
    """
    names = ("paper_case_summary.nc", "paper_case.csv", "paper_case.md", "fig10_motions.png", "fig11_actuators.png")
    return [out / n for n in names] + [_run_file(out, label) for label in (*labels, "mu+ga")]


def _check_demo_options(duration: float, seed: int, plot_window: tuple[float, float], tp: float) -> None:
    """Duration, seed and figure window within their limits (docs/guarantees.md)."""
    check_duration(duration, tp, FroudeScale(1.0))
    check_seed("seed", seed)
    start, end = (require_range("plot_window", v, 0.0, None, unit="s") for v in plot_window)
    if not start < end <= duration:
        raise InputError("plot_window", f"needs start < end <= duration ({duration:g} s), got {start:g} {end:g}")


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
