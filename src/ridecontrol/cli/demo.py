"""``ridecontrol demo``: the main job — design, the paper's case, the comparison table, the figures."""

from __future__ import annotations

import math
import time
from pathlib import Path

import click

from ..actuators.actuator_set import ActuatorLimits
from ..constants import KNOT, PAPER_MODEL_SCALE
from ..errors import InputError, require_range
from ..io import check_output_location, output_set, save_figure, write_netcdf, write_text
from ..metrics.tables import to_csv, to_markdown, to_text
from ..optimal.qp import ClarabelSolver
from ..plots.timeseries import ACTUATOR_PANELS, MOTION_PANELS, plot_panels
from ..report import write_report
from ..scaling import FroudeScale
from ..simulation.closedloop import LoopSettings
from ..simulation.plant import PLANT_KINDS
from ..simulation.scenario import Scenario
from ..study.attainable import comparison_tables, limits_for_runs
from ..study.paper_case import GA_RUN, TABLE_RUNS, ComparisonResult, paper_design_point, run_paper_case
from ..study.tables import comparison_rows
from ..uncertainty.lft import N_DELTA
from ..vessel.vessel import Vessel, load_vessel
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
    """The paper's case, SSN 5 in head seas at 41 kn (or the vessel data's top speed if lower): μ, PD, MPC, none."""
    t0 = time.perf_counter()
    out = Path(outdir)
    vessel = load_vessel(vessel_name)
    point = paper_design_point(vessel)
    sea, speed = point.sea_state, point.speed
    _check_demo_options(duration, seed, plot_window, sea.tp)
    check_output_location(design_cache, field="design_cache")
    files = demo_files(out, TABLE_RUNS + ((GA_RUN,) if ga else ()))
    with output_set(out, files, field="outdir") as outputs:
        click.echo(f"vessel {vessel.name}: SSN {sea.number} (Hs {sea.hs} m, Tp {sea.tp} s), head seas, "
                   f"{speed / KNOT:.1f} kn ({speed:.2f} m/s full scale{paper_model_note(vessel.name, speed)})")
        scenario = Scenario(sea, speed, duration=duration, seed=seed, dt=0.01)
        settings = LoopSettings()
        case = run_paper_case(vessel, scenario, design_cache, ga=ga, settings=settings, plant=plant_kind)
        click.echo(design_summary(case.controllers["mu"].metadata, point.uncertainty))
        result = case.comparison
        headers, rows = comparison_rows(result.summary, runs=TABLE_RUNS)
        _write_demo_files(outputs, out, vessel, scenario, result, plant_kind, tuple(plot_window))
        if not ga:  # an older --ga run's record must not outlive its set
            outputs.discard(_run_file(out, GA_RUN))
        attainable = out / "paper_case_attainable.md"
        if limit:  # the clairvoyant limits add a few CPU minutes per objective on a 30-minute record
            _attainable(vessel, scenario, result, settings, plant_kind, outputs.path(attainable))
        else:
            outputs.discard(attainable)
    click.echo("")
    click.echo(f"Paper's case on the {plant_kind} plant, {duration:.0f} s record "
               f"(statistics after {result.summary.attrs['start_time']:.0f} s):")
    click.echo(to_text(headers, rows))
    click.echo("pd: tuned on the μ design's weighted H∞ objective; pd-rms: tuned for the least RMS motion in this "
               "sea with the μ controller's RMS actuator demand as budget.")
    click.echo(limits_summary(result.summary, vessel.at(speed).actuators.limits))
    if ga:
        click.echo(allocator_summary(result))
    click.echo(f"wrote {out}/paper_case.md, paper_case.csv, fig10_motions.png, fig11_actuators.png, runs/*.nc "
               f"({time.perf_counter() - t0:.0f} s)")
    # The runs record the vessel's name; a vessel file is named by its path, so the report is given it.
    report_file, _ = write_report(out, out / "report.html", design_cache=design_cache,
                                  vessel_name=vessel_name if vessel_name != vessel.name else None,
                                  command=demo_command(vessel_name, outdir, duration, seed))
    again = f"ridecontrol report {out}" + (f" --vessel {vessel_name}" if vessel_name != vessel.name else "")
    click.echo(f"wrote {report_file} (open it in a browser; `{again}` writes it again)")


def paper_model_note(vessel_name: str, speed: float) -> str:
    """``", model 4.497 m/s at 1:22"`` for the paper's vessel ``wpc86`` (its towing-tank model); else ``""``.

    Parameters
    ----------
    vessel_name : str
        Name of the vessel flown (only ``wpc86`` had a model in the paper's tank).
    speed : float
        Full-scale speed [m/s].

    Returns
    -------
    str
        The note, with its leading comma, or an empty string.
    """
    if vessel_name != "wpc86":
        return ""
    return f", model {FroudeScale(PAPER_MODEL_SCALE).to_model(speed, 'm/s'):.3f} m/s at 1:{PAPER_MODEL_SCALE:g}"


def demo_command(vessel_name: str, outdir: str, duration: float, seed: int) -> str:
    """The command line recorded in the report (``--vessel`` named unless it is the default ``wpc86``).

    Parameters
    ----------
    vessel_name : str
        The ``--vessel`` given.
    outdir : str
        The ``--outdir`` given.
    duration : float
        Record length [s].
    seed : int
        Wave seed.

    Returns
    -------
    str
        E.g. ``"ridecontrol demo --vessel s175 --outdir demo --duration 200 --seed 1"``.
    """
    vessel = f" --vessel {vessel_name}" if vessel_name != "wpc86" else ""
    return f"ridecontrol demo{vessel} --outdir {outdir} --duration {duration:g} --seed {seed}"


def _write_demo_files(outputs, out: Path, vessel: Vessel, scenario: Scenario, result: ComparisonResult,
                      plant_kind: str, window: tuple[float, float]) -> None:
    """The summary, tables, run records and figures of the case, into the staging folder of ``outputs``."""
    headers, rows = comparison_rows(result.summary, runs=TABLE_RUNS)
    write_netcdf(result.summary, outputs.path(out / "paper_case_summary.nc"))
    write_text(to_csv(headers, rows), outputs.path(out / "paper_case.csv"))
    write_text(to_markdown(headers, rows), outputs.path(out / "paper_case.md"))
    for label, run in result.runs.items():
        write_netcdf(run.dataset, outputs.path(_run_file(out, label)))
    sea = scenario.sea_state
    where = f"SSN {sea.number}" if sea.number is not None else f"Hs {sea.hs:g} m, Tp {sea.tp:g} s"
    title = (f"{vessel.name}, {where}, {scenario.speed / KNOT:.0f} kn, head seas, seed {scenario.seed}, "
             f"{plant_kind} plant")
    motion_runs = {k: result.runs[k].dataset for k in ("none", "pd", "pd-rms", "mu")}
    save_figure(plot_panels(motion_runs, MOTION_PANELS, window=window, title=title),
                outputs.path(out / "fig10_motions.png"))
    save_figure(plot_panels({k: result.runs[k].dataset for k in ("pd", "pd-rms", "mu")}, ACTUATOR_PANELS,
                            window=window, title=title), outputs.path(out / "fig11_actuators.png"))


def _attainable(vessel: Vessel, scenario: Scenario, result: ComparisonResult, settings: LoopSettings,
                plant_kind: str, path: Path) -> None:
    """Print and write each controller's share of the attainable reduction (docs/limit-mpc.md)."""
    attainable = limits_for_runs(vessel, scenario, {k: v for k, v in result.runs.items() if k != GA_RUN},
                                 ClarabelSolver(), settings=settings, start_time=result.summary.attrs["start_time"],
                                 plant_kind=plant_kind)
    tables = comparison_tables(attainable)
    for table_title, table_headers, table_rows in tables:
        click.echo(table_title)
        click.echo(to_text(table_headers, table_rows))
    write_text(to_markdown(*tables[0][1:]), path)


def _run_file(out: Path, label: str) -> Path:
    """Record of one run in ``out/runs`` (``+`` is not safe in every file name)."""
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
    return [out / n for n in names] + [_run_file(out, label) for label in dict.fromkeys((*labels, GA_RUN))]


def _check_demo_options(duration: float, seed: int, plot_window: tuple[float, float], tp: float) -> None:
    """Duration, seed and figure window within their limits (docs/guarantees.md)."""
    check_duration(duration, tp, FroudeScale(1.0))
    check_seed("seed", seed)
    start, end = (require_range("plot_window", v, 0.0, None, unit="s") for v in plot_window)
    if not start < end <= duration:
        raise InputError("plot_window", f"needs start < end <= duration ({duration:g} s), got {start:g} {end:g}")


def design_summary(metadata: dict, uncertainty: float) -> str:
    """Margins of the μ design from the controller's metadata.

    Parameters
    ----------
    metadata : dict
        The μ controller's metadata (``mu_peaks``, ``vertex_check``).
    uncertainty : float
        Half-width of the coefficient box the design point asked for (0.2: ±20 %).

    Returns
    -------
    str
        The lines to print.
    """
    peaks = metadata.get("mu_peaks", {})
    vertices = metadata.get("vertex_check", {})
    box = f"±{100 * uncertainty:.0f} %"
    lines = ["μ design (D–K, best iterate): peak μ upper / lower"]
    for key, label in (("rs", f"robust stability ({N_DELTA} real δ, {box})"), ("np", "nominal performance"),
                       ("rp", "robust performance")):
        if f"{key}_upper" in peaks:
            lines.append(f"  {label:38s} {peaks[f'{key}_upper']:.3f} / {peaks.get(f'{key}_lower', float('nan')):.3f}")
    if vertices:
        lines.append(f"  vertices of the {box} box stable: {vertices['n_vertices'] - vertices['n_unstable']}"
                     f"/{vertices['n_vertices']}")
    return "\n".join(lines)


def limits_text(limits: ActuatorLimits) -> str:
    """The angle and rate limits in degrees, e.g. ``"±15° fin/flap, 0–15° tab, 13.5°/s"``.

    Parameters
    ----------
    limits : ActuatorLimits
        The actuators' limits.

    Returns
    -------
    str
        Fin and flap together where their ranges are equal, one rate where all are.
    """
    def span(i: int) -> str:
        lo, hi = math.degrees(limits.lower[i]), math.degrees(limits.upper[i])
        return f"±{hi:.3g}°" if math.isclose(lo, -hi) else f"{lo:.3g}–{hi:.3g}°"

    angles = ([f"{span(0)} fin/flap"] if span(0) == span(1) else [f"{span(0)} fin", f"{span(1)} flap"])
    rates = [f"{math.degrees(r):.3g}°/s" for r in limits.rate]
    rate = rates[0] if len(set(rates)) == 1 else f"rates fin {rates[0]}, flap {rates[1]}, tab {rates[2]}"
    return ", ".join([*angles, f"{span(2)} tab", rate])


def limits_summary(summary, limits: ActuatorLimits) -> str:
    """Largest angle, rate and limit excess of the controlled runs.

    Parameters
    ----------
    summary : xarray.Dataset
        Summary metrics over ``run`` (:func:`ridecontrol.study.paper_case.compare`).
    limits : ActuatorLimits
        The actuators' limits (named in the heading).

    Returns
    -------
    str
        The lines to print.
    """
    parts = []
    for run in summary["run"].values:
        if run == "none":
            continue
        s = summary.sel(run=run)
        parts.append(f"  {run}: max |fin| {math.degrees(float(s['max_fin_angle'])):.2f}°, "
                     f"max tab {math.degrees(float(s['max_tab_angle'])):.2f}°, "
                     f"max |fin rate| {math.degrees(float(s['max_fin_rate'])):.2f}°/s, "
                     f"limit excess {math.degrees(float(s['limit_violation'])):.2g}°")
    return f"actuator use (limits {limits_text(limits)}):\n" + "\n".join(parts)


def allocator_summary(result: ComparisonResult) -> str:
    """Exact vs GA + pattern search: closed-loop RMS difference, energy and time.

    Parameters
    ----------
    result : ComparisonResult
        A comparison with the runs ``"mu"`` and :data:`ridecontrol.study.paper_case.GA_RUN`.

    Returns
    -------
    str
        The lines to print.
    """
    s = result.summary
    rows = []
    for metric, label in (("rms_heave", "RMS heave"), ("rms_pitch", "RMS pitch"), ("msi_bow", "bow MSI")):
        a, b = float(s[metric].sel(run="mu")), float(s[metric].sel(run=GA_RUN))
        rows.append(f"{label} {100 * (b - a) / a:+.2f} %")
    ex, gen = result.runs["mu"], result.runs[GA_RUN]
    calls = ex.dataset.attrs["allocation_calls"]
    return ("allocators, μ controller — GA+PS vs exact: " + ", ".join(rows) + "\n"
            f"  driving energy exact {float(s['driving_energy'].sel(run='mu')) / 1e3:.1f} kJ, "
            f"GA+PS {float(s['driving_energy'].sel(run=GA_RUN)) / 1e3:.1f} kJ; "
            f"time per call exact {1e6 * ex.allocation_seconds / calls:.0f} µs, "
            f"GA+PS {1e3 * gen.allocation_seconds / calls:.2f} ms; "
            f"run time exact {ex.wall_seconds:.1f} s, GA+PS {gen.wall_seconds:.1f} s")


__all__ = ["allocator_summary", "demo", "demo_command", "demo_files", "design_summary", "limits_summary", "limits_text",
           "paper_model_note"]
