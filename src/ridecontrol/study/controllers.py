"""Obtain the controllers a study compares: designed once per design point, cached as files.

A design point is (vessel, speed, sea state, uncertainty). The μ controller is
designed by D–K iteration (:func:`ridecontrol.robust.design.design_mu_controller`);
the ``pd`` and ``pid`` baselines are tuned on the same weighted generalised plant
(:func:`ridecontrol.baseline.tuning.tune_baseline`), and ``pd-rms`` is a PD tuned
for the least RMS motion in the design sea with the μ controller's RMS actuator
demand as its budget (:func:`ridecontrol.baseline.tuning.tune_baseline_rms`) — the
like-for-like baseline. Files land in a cache folder
and are reused when present, so an interrupted or repeated study does not
design again.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..constants import KNOT
from ..controller import LinearController, load_controller
from ..vessel.vessel import Vessel
from ..waves.spectra import SeaState


@dataclass(frozen=True)
class DesignPoint:
    """Where a controller is designed.

    Parameters
    ----------
    speed : float
        Full-scale speed [m/s].
    sea_state : SeaState
        Design sea (Hs, Tp).
    uncertainty : float
        Relative size of the coefficient box (0.2 = ±20 %).
    """

    speed: float
    sea_state: SeaState
    uncertainty: float = 0.2

    def key(self, vessel: Vessel) -> str:
        """File-name-safe identifier of the point for this vessel."""
        return (f"{vessel.name}_{self.speed / KNOT:.2f}kn_hs{self.sea_state.hs:.2f}_tp{self.sea_state.tp:.2f}"
                f"_p{self.uncertainty:.2f}")


def design_point_case(vessel: Vessel, point: DesignPoint):
    """The :class:`ridecontrol.robust.design.DesignCase` of a design point."""
    from ..robust.design import design_case

    return design_case(vessel, point.speed, point.sea_state.hs, point.sea_state.tp,
                       sea_state_number=point.sea_state.number)


def design_mu(vessel: Vessel, point: DesignPoint, say: Callable[[str], None] | None = None):
    """Design the μ controller of a design point (not cached).

    Returns
    -------
    ridecontrol.robust.design.MuDesign
        Controller, μ curves, vertex check and D–K history.
    """
    from ..robust.design import design_mu_controller

    return design_mu_controller(design_point_case(vessel, point), uncertainty=point.uncertainty,
                                name=f"{point.key(vessel)}-mu", progress=say)


def cached_controllers(vessel: Vessel, point: DesignPoint, kinds: tuple[str, ...], cache_dir: str | Path,
                       say: Callable[[str], None] | None = None) -> dict[str, Path]:
    """Controller files of the given kinds at a design point, designing the missing ones.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    point : DesignPoint
        Design point.
    kinds : tuple of str
        Any of ``"mu"``, ``"pd"``, ``"pid"``, ``"pd-rms"``, ``"mpc"`` (an MPC design file; needs no μ design).
    cache_dir : path-like
        Folder of the cached files ``<key>-<kind>.nc``.
    say : callable, optional
        Progress messages.

    Returns
    -------
    dict
        Kind → file.
    """
    from ..baseline.tuning import tune_baseline, tune_baseline_rms
    from ..robust.design import closed_loop_rms

    folder = Path(cache_dir)
    folder.mkdir(parents=True, exist_ok=True)
    paths = {k: folder / f"{point.key(vessel)}-{k}.nc" for k in kinds}
    missing = [k for k in kinds if not paths[k].exists()]
    if "mpc" in missing:
        from ..optimal.mpc_file import MpcDesign

        MpcDesign(name=f"{point.key(vessel)}-mpc", speed=point.speed, sea_state=point.sea_state).save(paths["mpc"])
        missing.remove("mpc")
    if not missing:
        return paths
    say = say or (lambda _msg: None)
    say(f"designing {', '.join(missing)} for {point.key(vessel)}")
    design = design_mu(vessel, point, say)
    if "mu" in missing:
        design.controller.save(paths["mu"])
    for kind in (k for k in missing if k in ("pd", "pid")):
        tuned = tune_baseline(design.generalised_plant, kind, name=f"{point.key(vessel)}-{kind}")
        tuned.controller.save(paths[kind])
    if "pd-rms" in missing:
        case = design.case
        budget = closed_loop_rms(case.coefficients, design.controller.system, case.encounter_grid,
                                 case.motion_density)["demand"]
        tuned = tune_baseline_rms(case, budget, name=f"{point.key(vessel)}-pd-rms")
        tuned.controller.save(paths["pd-rms"])
    return paths


def load_all(paths: dict[str, Path]) -> dict[str, LinearController]:
    """Load every controller file of a mapping.

    Parameters
    ----------
    paths : dict
        Label → file.

    Returns
    -------
    dict
        Label → LinearController (or MpcDesign for an MPC file).
    """
    from ..optimal.mpc_file import load_any_controller

    return {k: load_any_controller(p) for k, p in paths.items()}
