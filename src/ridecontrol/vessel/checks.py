"""The vessel-level check of a hydrodynamic data file: is the uncontrolled vessel stable?

The hull's own rules live in :mod:`ridecontrol.hydro.physics` (run by every
hydro loader). Whether the vessel is stable with its foils held still also needs
the foils' passive damping, which the actuators know; actuators and hydro are
neighbours in the layers (``docs/architecture.md``), so this check sits here, above
both, and every vessel loader (:func:`ridecontrol.vessel.vessel.load_vessel`,
``ridecontrol hydro check``) runs it.
"""

from __future__ import annotations

import functools
import os
import tomllib
from pathlib import Path

import numpy as np
import xarray as xr

from ..constants import RHO_SEAWATER
from ..hydro.dataset import load_hydro_dataset, validate_hydro_dataset
from ..hydro.physics import check_matrices, check_open_loop_stability
from ..errors import DataFileError
from ..model.vessel_file import parse_vessel_description
from ..model.vessel_types import ActuatorLayout
from .appendages import passive_foil_matrices

__all__ = ["VESSEL_FILE_ATTRIBUTE", "check_vessel_data", "dataset_actuator_layout", "foil_damping_by_speed",
           "load_vessel_data"]

VESSEL_FILE_ATTRIBUTE: str = "vessel_file_toml"
"""Global attribute of a built dataset holding the text of the vessel file it was built from."""


@functools.lru_cache(maxsize=16)
def _layout_of_vessel_file(text: str, where: str) -> ActuatorLayout:
    """The actuator layout of a vessel file's text (parsed once per text)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise DataFileError(where, f"the stored vessel file is not valid TOML: {err}") from None
    return parse_vessel_description(data, where, folder=None).layout


def dataset_actuator_layout(attrs, source: str = "<memory>") -> ActuatorLayout:
    """The actuators of a dataset: its stored vessel file if any, else the position attributes (wpc86 sizes).

    Parameters
    ----------
    attrs : mapping
        Global attributes of a hydrodynamic dataset.
    source : str
        Name of the dataset, used in errors.

    Returns
    -------
    ActuatorLayout
        Positions and counts, with sizes and limits when a vessel file is stored.
    """
    text = attrs.get(VESSEL_FILE_ATTRIBUTE)
    if text is None:
        return ActuatorLayout.from_attributes(attrs)
    return _layout_of_vessel_file(str(text), f"{source}:{VESSEL_FILE_ATTRIBUTE}")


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
    layout = dataset_actuator_layout(ds.attrs)
    rho = float(ds.attrs.get("rho", RHO_SEAWATER))
    return {float(u): passive_foil_matrices(float(u), layout, rho)[0] for u in ds["forward_speed"].values}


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
