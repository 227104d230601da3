"""Open-loop seakeeping simulation: the fluid-memory plant (default) or the constant-coefficient one."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..model.statespace import HeavePitchCoefficients
from ..vessel.vessel import Vessel
from .plant import LinearPlant, first_order_hold, propagate_linear
from .results import motion_dataset
from .scenario import Scenario, design_coefficients, flown_plant, wave_forcing


def simulate_open_loop(vessel: Vessel, scenario: Scenario,
                       coefficients: HeavePitchCoefficients | None = None,
                       show_progress: bool = False, plant: str | LinearPlant = "memory") -> xr.Dataset:
    """Simulate the uncontrolled vessel in irregular head seas.

    The wave force is linear between samples, so the first-order-hold
    discretisation is exact for the sampled forcing; the vessel starts at rest.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    scenario : Scenario
        Sea, speed, duration, seed, time step.
    coefficients : HeavePitchCoefficients, optional
        Constant coefficients (of the ``constant`` plant, and recorded in the
        result); default: at the peak of the encounter spectrum.
    show_progress : bool
        Show a progress bar.
    plant : str or LinearPlant
        ``"memory"`` (Cummins, frequency-dependent), ``"constant"`` (paper eq. 5)
        or a plant object.

    Returns
    -------
    xarray.Dataset
        Time histories (see :func:`ridecontrol.simulation.results.motion_dataset`).
    """
    coeffs = coefficients if coefficients is not None else design_coefficients(vessel, scenario)
    kind = plant if isinstance(plant, str) else "custom"
    plant = flown_plant(vessel, scenario, plant, coeffs) if isinstance(plant, str) else plant
    forcing = wave_forcing(vessel, scenario)
    hold = first_order_hold(plant.a, plant.b_wave, scenario.dt)
    bar = _progress_bar(show_progress, forcing.time.size, "open-loop")
    outputs = propagate_linear(hold, forcing.force, np.zeros(plant.n_states), n_chunks=20 if bar else 1,
                               progress=bar.update if bar else None, output=plant.motion_output())
    if bar:
        bar.close()
    states = outputs[:, :4]
    acc = plant.accelerations_from_output(outputs, forcing.force)
    return motion_dataset(vessel, scenario, coeffs, forcing, states, acc, controller="none", plant=kind)


def _progress_bar(enabled: bool, total: int, label: str):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc=label, unit="step", unit_scale=True, leave=False)
