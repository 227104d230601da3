"""One controller design at one speed and sea, as ``ridecontrol design`` runs it.

The μ controller comes from :func:`ridecontrol.design.mu_design.design_mu_controller`;
a PD/PID baseline is tuned on the same weighted generalised plant
(:func:`ridecontrol.design.baseline_tuning.tune_baseline`) and analysed the same way (μ curves,
the 2⁸ vertices, the static-gain rule), so that both files carry the same metadata;
an MPC design file holds only its design point and tuning (its matrices are built
for each run's loop).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass

import xarray as xr

from ..controller import LinearController
from ..design.baseline_tuning import tune_baseline
from ..design.case import DesignCase, design_case
from ..design.heave_pitch_loop import VertexCheck, vertex_check
from ..design.mpc_file import MpcDesign
from ..design.mu_design import design_mu_controller, mu_analysis, mu_peaks
from ..design.plant import design_frequency_grid, weighted_generalised_plant
from ..design.static_gain import static_gain_check
from ..design.weights import STATIC_FLOOR
from ..uncertainty import uncertain_plant
from ..vessel.vessel import Vessel
from ..waves.spectra import SeaState

__all__ = ["CONTROLLER_KINDS", "DESIGN_JOBS", "DesignJob", "DesignSettings", "design_controller"]

logger = logging.getLogger(__name__)

@dataclass(frozen=True)
class DesignSettings:
    """The design's tuning (the options of ``ridecontrol design``).

    Parameters
    ----------
    kind : str
        One of :data:`CONTROLLER_KINDS`.
    uncertainty : float
        Relative perturbation of the eight coefficients (0.2 = ±20 %).
    performance_target : float
        Residual motion fraction r of the performance weight.
    authority_factor : float
        Multiplier on the simultaneous force and moment authority.
    max_iter : int
        Most D–K iterations (μ only).
    real : str
        ``"complex-cover"`` or ``"mixed"`` (μ only).
    objective : str
        ``"motions"`` or ``"bow-msi"`` (μ only).
    x_point : float or None
        Position of the MSI channel [m]; None: the bow (μ only).
    static_floor : float
        Floor φ of the low-frequency control weight (μ and PD/PID;
        :func:`ridecontrol.design.weights.static_control_weight`); 1: none.
    """

    kind: str = "mu"
    uncertainty: float = 0.2
    performance_target: float = 0.5
    authority_factor: float = 1.5
    max_iter: int = 3
    real: str = "complex-cover"
    objective: str = "motions"
    x_point: float | None = None
    static_floor: float = STATIC_FLOOR


@dataclass(frozen=True)
class DesignJob:
    """A designed controller with its analysis.

    Parameters
    ----------
    case : DesignCase
        Coefficients, disturbance band and authority the controller was designed for.
    controller : LinearController or MpcDesign
        The design.
    mu : xarray.Dataset or None
        μ curves of a linear controller (None for the MPC).
    vertices : VertexCheck or None
        Closed-loop stability at the vertices of the box (None for the MPC).
    """

    case: DesignCase
    controller: LinearController | MpcDesign
    mu: xr.Dataset | None = None
    vertices: VertexCheck | None = None

    def peaks(self) -> dict[str, float]:
        """Peak of each μ curve over frequency (empty for the MPC).

        Returns
        -------
        dict
            Curve name → peak.
        """
        return {} if self.mu is None else mu_peaks(self.mu)


def design_controller(vessel: Vessel, speed: float, sea_state: SeaState, spectrum: str,
                      settings: DesignSettings) -> DesignJob:
    """Design the controller of ``settings.kind`` at this speed and sea.

    Parameters
    ----------
    vessel : Vessel
        Its coefficients at the design encounter frequency and its actuator layout are designed on.
    speed : float
        Design speed, full scale [m/s].
    sea_state : SeaState
        Design sea, full scale: it sets the disturbance band and the design frequency.
    spectrum : str
        Wave spectrum name (:data:`ridecontrol.waves.spectra.SPECTRA`).
    settings : DesignSettings
        Kind and tuning.

    Returns
    -------
    DesignJob
        The design and its analysis.
    """
    case = design_case(vessel.at(speed), sea_state.hs, sea_state.tp, spectrum=spectrum,
                       sea_state_number=sea_state.number)
    d = case.description
    logger.info("design case: %s at %.2f m/s, Hs %.2f m, Tp %.2f s (%s); coefficients at encounter frequency "
                "%.3f rad/s", d["vessel"], d["speed_ms"], d["hs_m"], d["tp_s"], d["spectrum"],
                d["design_encounter_omega_rad_s"])
    name = f"{d['vessel']}-{d['speed_ms']:.2f}ms-{settings.kind}"
    return DESIGN_JOBS[settings.kind](vessel, case, settings, name)


def _mpc_job(vessel: Vessel, case: DesignCase, settings: DesignSettings, name: str) -> DesignJob:
    """An MPC design file: its design point and tuning only (the matrices are built for each run's loop)."""
    d = case.description
    return DesignJob(case, MpcDesign(name=name, speed=d["speed_ms"],
                                     sea_state=SeaState(hs=d["hs_m"], tp=d["tp_s"], number=d["sea_state"])))


def _mu_job(vessel: Vessel, case: DesignCase, settings: DesignSettings, name: str) -> DesignJob:
    """D–K (or D–G–K) μ-synthesis of the case."""
    x_point = settings.x_point
    if settings.objective != "motions" and x_point is None:
        x_point = float(vessel.x_bow)
    factor = (settings.authority_factor, settings.authority_factor)
    res = design_mu_controller(case, uncertainty=settings.uncertainty,
                               performance_target=settings.performance_target, authority_factor=factor,
                               max_iter=settings.max_iter, real=settings.real, objective=settings.objective,
                               x_point=x_point, static_floor=settings.static_floor, name=name)
    return DesignJob(case, res.controller, res.mu, res.vertices)


def _baseline_job(vessel: Vessel, case: DesignCase, settings: DesignSettings, name: str) -> DesignJob:
    """A PD/PID baseline tuned on the weighted nominal objective, analysed as the μ design is."""
    factor = (settings.authority_factor, settings.authority_factor)
    gp = weighted_generalised_plant(case, uncertainty=settings.uncertainty,
                                    performance_target=settings.performance_target, authority_factor=factor,
                                    static_floor=settings.static_floor)
    logger.info("tuning %s on the weighted nominal objective", settings.kind.upper())
    tuned = tune_baseline(gp, settings.kind, name=name)
    system = tuned.controller.system
    mu = mu_analysis(gp, gp.scaled_controller(system), design_frequency_grid(case.coefficients, case.band))
    vertices = vertex_check(uncertain_plant(gp.box), system)
    job = DesignJob(case, tuned.controller, mu, vertices)
    metadata = {**tuned.controller.metadata, **case.description, "uncertainty": settings.uncertainty,
                "weights": gp.weights.parameters, "performance_scale": gp.performance_scale,
                "mu_peaks": job.peaks(), "static_gain": static_gain_check(system, case.coefficients),
                "vertex_check": {"n_vertices": len(vertices.vertices), "n_unstable": vertices.n_unstable,
                                 "worst_spectral_abscissa": vertices.worst}}
    controller = LinearController(system, name=tuned.controller.name, kind=settings.kind, metadata=metadata)
    return DesignJob(case, controller, mu, vertices)


DESIGN_JOBS: dict[str, Callable[[Vessel, DesignCase, DesignSettings, str], DesignJob]] = {
    "mu": _mu_job, "pd": _baseline_job, "pid": _baseline_job, "mpc": _mpc_job}
"""Controller kind → its design (vessel, case, settings, file name): the one dispatch on the kind of a design."""

CONTROLLER_KINDS: tuple[str, ...] = tuple(DESIGN_JOBS)
"""What ``ridecontrol design`` designs: D–K μ-synthesis, the PD/PID baselines, the MPC."""
