"""``ridecontrol table4`` and ``ridecontrol robustness``: the paper's Table 4 analogue and Monte Carlo."""

from __future__ import annotations

from pathlib import Path

import click

from ..constants import KNOT
from ..errors import InputError
from ..io import write_netcdf, write_text
from ..metrics.tables import to_csv, to_markdown, to_text
from ..simulation.scenario import Scenario
from ..study.controllers import DesignPoint, cached_controllers
from ..study.evaluation import ALLOCATORS, AllocatorChoice
from ..study.grid import DEFAULT_GRID, GridCase, GridSettings, run_grid
from ..study.robustness import RobustnessSettings, monte_carlo, spread_rows
from ..study.tables import grid_rows
from ..vessel.particulars import WPC86_DESIGN_SPEED_KN
from ..vessel.vessel import load_vessel
from ..waves.spectra import nato_sea_state

DESIGN_SEA_STATE = 5
"""Controllers are designed at SSN 5 for each speed and scheduled on speed only."""


def parse_cases(text: str | None) -> tuple[GridCase, ...]:
    """Grid cases from ``"SSN:KN,SSN:KN,..."`` (default: :data:`DEFAULT_GRID`).

    Parameters
    ----------
    text : str or None
        Comma-separated ``sea_state:speed_kn`` pairs.

    Returns
    -------
    tuple of GridCase
        The cases.
    """
    if not text:
        return DEFAULT_GRID
    cases = []
    for item in text.split(","):
        try:
            ssn, kn = item.split(":")
            cases.append(GridCase(int(ssn), float(kn)))
        except ValueError:
            raise InputError("cases", f"expected SSN:KN pairs like 5:41.0, got {item!r}") from None
    return tuple(cases)


@click.command("table4")
@click.option("--vessel", "vessel_name", default="wpc86", show_default=True)
@click.option("--cases", default=None, help="SSN:KN pairs, e.g. '3:28.14,5:41'; default 3-6 × 28.14, 41 kn.")
@click.option("--outdir", type=click.Path(file_okay=False), default="table4", show_default=True)
@click.option("--duration", type=float, default=1200.0, show_default=True, help="Record per case [s].")
@click.option("--seed", type=int, default=1, show_default=True)
@click.option("--allocator", "allocator_name", type=click.Choice(sorted(ALLOCATORS)), default="exact",
              show_default=True)
@click.option("--jobs", type=int, default=2, show_default=True, help="Worker processes.")
@click.option("--scheduler", default=None, help="Address of an existing Dask scheduler to run the cases on.")
@click.option("--design-cache", type=click.Path(file_okay=False), default=".ridecontrol/controllers",
              show_default=True)
def table4(vessel_name, cases, outdir, duration, seed, allocator_name, jobs, scheduler, design_cache) -> None:
    """Vertical motions over a grid of sea states × speeds: uncontrolled, PD and μ (resumable)."""
    vessel = load_vessel(vessel_name)
    grid_cases = parse_cases(cases)
    for case in grid_cases:
        nato_sea_state(case.sea_state)
        vessel.check_speed(case.speed, field="cases speed")
    design_sea = nato_sea_state(DESIGN_SEA_STATE)

    def controllers_for(case: GridCase) -> dict[str, str]:
        point = DesignPoint(speed=case.speed, sea_state=design_sea)
        files = cached_controllers(vessel, point, ("mu", "pd", "pd-rms", "mpc"), design_cache, say=click.echo)
        return {"pd": str(files["pd"]), "pd-rms": str(files["pd-rms"]), "mu": str(files["mu"]), "mpc": str(files["mpc"])}

    settings = GridSettings(vessel=vessel_name, duration=duration, seed=seed,
                            allocator=AllocatorChoice(ALLOCATORS[allocator_name]))
    result = run_grid(grid_cases, controllers_for, settings, outdir, n_jobs=jobs, scheduler=scheduler)
    headers, rows = grid_rows(result)
    out = Path(outdir)
    write_netcdf(result, out / "table4.nc")
    write_text(to_csv(headers, rows), out / "table4.csv")
    write_text(to_markdown(headers, rows), out / "table4.md")
    click.echo(to_text(headers, rows))
    click.echo(f"wrote {out}/table4.md, table4.csv, table4.nc")


@click.command("robustness")
@click.option("--vessel", "vessel_name", default="wpc86", show_default=True)
@click.option("--samples", type=int, default=50, show_default=True, help="Monte Carlo samples of the box.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the samples.")
@click.option("--wave-seed", type=int, default=1, show_default=True)
@click.option("--uncertainty", type=float, default=0.2, show_default=True, help="Relative box size.")
@click.option("--duration", type=float, default=600.0, show_default=True, help="Record per sample [s].")
@click.option("--speed-kn", type=float, default=WPC86_DESIGN_SPEED_KN, show_default=True)
@click.option("--sea-state", type=int, default=5, show_default=True)
@click.option("--jobs", type=int, default=2, show_default=True)
@click.option("--outdir", type=click.Path(file_okay=False), default="robustness", show_default=True)
@click.option("--design-cache", type=click.Path(file_okay=False), default=".ridecontrol/controllers",
              show_default=True)
def robustness(vessel_name, samples, seed, wave_seed, uncertainty, duration, speed_kn, sea_state, jobs, outdir,
               design_cache) -> None:
    """Monte Carlo over the ±uncertainty coefficient box, plus the μ-analysis worst case."""
    from ..study.worst_case import worst_case_delta

    vessel = load_vessel(vessel_name)
    speed = vessel.check_speed(speed_kn * KNOT, field="speed_kn")
    sea = nato_sea_state(sea_state)
    point = DesignPoint(speed=speed, sea_state=sea, uncertainty=uncertainty)
    files = cached_controllers(vessel, point, ("mu", "pd", "pd-rms", "mpc"), design_cache, say=click.echo)
    delta, mu_peak, omega = worst_case_delta(vessel, point, files["mu"])
    click.echo(f"μ-analysis worst case: robust-stability μ lower bound {mu_peak:.3f} at {omega:.3f} rad/s; "
               f"δ on the box boundary = [{', '.join(f'{d:+.2f}' for d in delta)}]")
    settings = RobustnessSettings(vessel=vessel_name, scenario=Scenario(sea, speed, duration=duration,
                                                                        seed=wave_seed, dt=0.01),
                                  uncertainty=uncertainty, allocator=AllocatorChoice(ALLOCATORS["exact"]))
    mc = monte_carlo({k: str(files[k]) for k in ("pd", "pd-rms", "mu", "mpc")}, settings, n_samples=samples, seed=seed,
                     extra_points={"nominal": [0.0] * 8, "mu_worst": delta}, n_jobs=jobs)
    headers, rows = spread_rows(mc, mc.sel(sample="nominal"))
    out = Path(outdir)
    write_netcdf(mc, out / "robustness.nc")
    write_text(to_csv(headers, rows), out / "robustness.csv")
    write_text(to_markdown(headers, rows), out / "robustness.md")
    click.echo(to_text(headers, rows))
    n_unstable = int((~mc["stable"]).sum())
    click.echo(f"closed loops unstable: {n_unstable} of {mc['stable'].size}; wrote {out}/robustness.md")
    if n_unstable:
        raise SystemExit(1)


__all__ = ["parse_cases", "robustness", "table4"]
