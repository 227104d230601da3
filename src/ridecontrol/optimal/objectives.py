"""Motion objectives of the clairvoyant limit and the MPC: weighted mean squares of the motion outputs.

Each objective is ``J = Σ_o w_o · mean(y_o²)`` over the statistics window, with
``y_o`` the outputs of :data:`ridecontrol.optimal.actuation.OUTPUTS` and the
weights normalised by the uncontrolled RMS of the same record, so that
``J = (RMS_controlled / RMS_uncontrolled)²`` for a single-output objective and
``blend`` is the mean of the three squared ratios the study tables report
(heave, pitch, and bow vertical acceleration — the acceleration that sets the
bow MSI).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .actuation import OUTPUTS

__all__ = ["OBJECTIVES", "MotionObjective", "motion_objective", "output_records"]

OBJECTIVES: dict[str, dict[str, float]] = {
    "pitch": {"pitch": 1.0},
    "heave": {"heave": 1.0},
    "bow-acc": {"bow_acceleration": 1.0},
    "blend": {"heave": 1.0 / 3.0, "pitch": 1.0 / 3.0, "bow_acceleration": 1.0 / 3.0},
}
"""Objective name → relative weight of each output (before normalisation)."""


@dataclass(frozen=True)
class MotionObjective:
    """A weighted mean-square objective on the motion outputs.

    Parameters
    ----------
    name : str
        Key of :data:`OBJECTIVES`: the output(s) whose mean square is weighted.
    weights : ndarray, shape (len(OUTPUTS),)
        Weight of each output's mean square [1/unit²].
    """

    name: str
    weights: np.ndarray

    def value(self, outputs: np.ndarray) -> float:
        """``Σ_o w_o mean(y_o²)`` of output samples.

        Parameters
        ----------
        outputs : ndarray, shape (n, len(OUTPUTS))
            Output samples.

        Returns
        -------
        float
            The weighted mean square.
        """
        return float(np.mean(outputs**2, axis=0) @ self.weights)


def motion_objective(name: str, reference_rms: np.ndarray) -> MotionObjective:
    """The objective of a name, normalised by the uncontrolled RMS of each output.

    Parameters
    ----------
    name : str
        One of :data:`OBJECTIVES`.
    reference_rms : ndarray, shape (len(OUTPUTS),)
        Uncontrolled RMS of each output on the record (> 0 where weighted).

    Returns
    -------
    MotionObjective
        Weight of each output: its weight in :data:`OBJECTIVES` over the reference's mean square.

    Raises
    ------
    InputError
        If the name is unknown or a weighted output has no positive reference RMS.
    """
    if name not in OBJECTIVES:
        raise InputError("objective", f"must be one of {', '.join(OBJECTIVES)}, got {name!r}")
    ref = np.asarray(reference_rms, dtype=float)
    weights = np.zeros(len(OUTPUTS))
    for output, w in OBJECTIVES[name].items():
        i = OUTPUTS.index(output)
        if not ref[i] > 0.0:
            raise InputError("reference_rms", f"the uncontrolled RMS of {output} must be > 0 to normalise by it")
        weights[i] = w / ref[i] ** 2
    return MotionObjective(name, weights)


def output_records(ds) -> np.ndarray:
    """The objective outputs of a simulation result, shape (n, len(OUTPUTS)).

    Parameters
    ----------
    ds : xarray.Dataset
        A result of ``simulate`` (full scale).

    Returns
    -------
    ndarray
        Heave, pitch, heave and pitch acceleration, bow vertical acceleration.
    """
    x_bow = float(ds.attrs["x_bow"])
    acc3, acc5 = ds["heave_acceleration"].values, ds["pitch_acceleration"].values
    return np.stack([ds["heave"].values, ds["pitch"].values, acc3, acc5, acc3 - x_bow * acc5], axis=1)
