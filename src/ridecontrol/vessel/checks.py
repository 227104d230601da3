"""The vessel-level check of a hydrodynamic data file: is the uncontrolled vessel stable?

The hull's own rules live in :mod:`ridecontrol.hydro.physics` (run by every
hydro loader). Whether the vessel is stable with its foils held still also needs
the foils' passive damping, which the actuators know; actuators and hydro are
neighbours in the layers (``docs/architecture.md``), so this check sits here, above
both, and every vessel loader (:func:`ridecontrol.vessel.vessel.load_vessel`,
``ridecontrol hydro check``) runs it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from ..constants import RHO_SEAWATER
from ..hydro.dataset import load_hydro_dataset, validate_hydro_dataset
from ..hydro.physics import check_matrices, check_open_loop_stability
from ..model.particulars import ActuatorLayout
from .appendages import passive_foil_damping


def foil_damping_by_speed(ds: xr.Dataset) -> dict[float, np.ndarray]:
    """Passive damping of the default T-foils held still, at each stored speed (as :class:`Vessel` adds it).

    Parameters
    ----------
    ds : xarray.Dataset
        Hydrodynamic dataset (its attributes already checked).

    Returns
    -------
    dict
        Speed [m/s] → 2×2 damping matrix [k, j].
    """
    layout = ActuatorLayout.from_attributes(ds.attrs)
    rho = float(ds.attrs.get("rho", RHO_SEAWATER))
    return {float(u): passive_foil_damping(float(u), layout, rho) for u in ds["forward_speed"].values}


def check_vessel_data(ds: xr.Dataset, source: str = "<memory>") -> xr.Dataset:
    """Every check of a vessel's data file: the hydro schema and physics, then open-loop stability.

    Parameters
    ----------
    ds : xarray.Dataset
        A vessel's hydrodynamic data (hull coefficients and attributes).
    source : str
        File name (or other label) that starts each error's field.

    Returns
    -------
    xarray.Dataset
        ``ds`` itself, unchanged.

    Raises
    ------
    DataFileError
        Naming ``source:field`` and what is wrong (``source:stability`` for an
        unstable uncontrolled vessel).
    """
    validate_hydro_dataset(ds, source)
    inertia, stiffness = check_matrices(ds, source)
    check_open_loop_stability(ds, inertia, stiffness, foil_damping_by_speed(ds), source)
    return ds


def load_vessel_data(path: str | os.PathLike[str]) -> xr.Dataset:
    """Read a hydrodynamic NetCDF file and run every check of :func:`check_vessel_data`.

    Parameters
    ----------
    path : path-like
        File of the schema in ``docs/conventions.md``.

    Returns
    -------
    xarray.Dataset
        The data, loaded into memory.
    """
    return check_vessel_data(load_hydro_dataset(path), source=str(Path(path)))
