"""The vessel of a Monte Carlo sample: a point of the coefficient box applied to the plant that is flown.

A sample's δ perturbs the eight coefficients A33…B55 inside the ±p box (paper §4). On the
``constant`` plant (paper eq. 5) the perturbed coefficients are flown directly; on the
fluid-memory plant their ratio to the nominal ones, (1 + p δ), scales the hull's A_kj(ω) and
B_kj(ω) at every frequency and the radiation system is refitted (the foils' lift is not
perturbed). The robustness study's controllers (:mod:`ridecontrol.study.robustness`) and the
sample's clairvoyant limits (:mod:`ridecontrol.study.case_limit`) fly the same plant.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..model.coefficients import HeavePitchCoefficients
from ..vessel.plant import LinearPlant
from ..simulation.scenario import Scenario, design_coefficients, memory_plant
from ..uncertainty.lft import parameter_box
from ..vessel.vessel import VesselAtSpeed

__all__ = ["perturbed_plant", "plant_object"]


def perturbed_plant(vessel_at_speed: VesselAtSpeed, scenario: Scenario, kind: str, uncertainty: float,
                    delta: Sequence[float]) -> tuple[str | LinearPlant, HeavePitchCoefficients | None]:
    """The plant of a sample as the simulator takes it: (``"constant"``, perturbed coefficients) or (memory plant, None).

    Parameters
    ----------
    vessel_at_speed : VesselAtSpeed
        The nominal vessel and its hydrodynamic data, at the scenario's speed.
    scenario : Scenario
        The sample's record; its speed and design encounter frequency give the nominal coefficients.
    kind : str
        Plant kind, ``"memory"`` or ``"constant"``.
    uncertainty : float
        Relative size of the box (0.2 = ±20 %).
    delta : sequence of float, length 8
        Normalised perturbation of A33…B55 (|δ_i| ≤ 1 inside the box).

    Returns
    -------
    tuple
        ``(plant, true_coefficients)`` for :func:`ridecontrol.study.evaluation.run_controller`.
    """
    nominal = design_coefficients(vessel_at_speed, scenario)
    true = parameter_box(nominal, uncertainty).coefficients(np.asarray(delta, dtype=float))
    if kind == "constant":
        return "constant", true
    with np.errstate(divide="ignore", invalid="ignore"):
        scale_a = np.where(nominal.added_mass != 0, true.added_mass / nominal.added_mass, 1.0)
        scale_b = np.where(nominal.damping != 0, true.damping / nominal.damping, 1.0)
    return memory_plant(vessel_at_speed, scale_a, scale_b), None


def plant_object(plant: str | LinearPlant, true_coefficients: HeavePitchCoefficients | None) -> LinearPlant:
    """The plant object the simulator builds from :func:`perturbed_plant`'s pair (e.g. for the limit's QP).

    Parameters
    ----------
    plant : str or LinearPlant
        ``"constant"`` or the perturbed fluid-memory plant.
    true_coefficients : HeavePitchCoefficients or None
        The perturbed coefficients of the ``constant`` plant.

    Returns
    -------
    LinearPlant
        Paper eq. 5 with the perturbed coefficients, or the fluid-memory plant itself.
    """
    return LinearPlant.from_coefficients(true_coefficients) if isinstance(plant, str) else plant
