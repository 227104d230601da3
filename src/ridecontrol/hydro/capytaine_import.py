"""Bring a user's own Capytaine results into ridecontrol's hydrodynamic format.

Capytaine (≥ 2.0) solves radiation and diffraction problems with a
``forward_speed``; :func:`capytaine.assemble_dataset` then gives, per speed, a
Dataset over the wave frequency ``omega`` with ``encounter_omega`` as a
coordinate, in the same e^{−iωt} convention, axes and dof names as ridecontrol.
:func:`from_capytaine` stacks such Datasets (one or several speeds) into the
schema of ``docs/conventions.md``, keeping heave and pitch in head seas.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..constants import GRAVITY, RHO_SEAWATER
from ..errors import InputError
from ..model.dofs import DOFS
from .dataset import make_hydro_dataset, validate_hydro_dataset

__all__ = ["from_capytaine"]


def _speed_of(ds: xr.Dataset) -> float:
    """Forward speed of one Capytaine dataset (0 if it has none)."""
    if "forward_speed" not in ds.coords:
        return 0.0
    values = np.atleast_1d(ds["forward_speed"].values)
    if values.size != 1:
        raise InputError("forward_speed", "give one Capytaine dataset per forward speed")
    return float(values[0])


def _head_seas(ds: xr.Dataset) -> xr.Dataset:
    """The head-sea (wave_direction = π) slice of a Capytaine dataset."""
    if "wave_direction" not in ds.dims:
        return ds
    directions = np.asarray(ds["wave_direction"].values, dtype=float)
    i = int(np.argmin(np.abs(np.angle(np.exp(1j * (directions - np.pi))))))
    if abs(np.angle(np.exp(1j * (directions[i] - np.pi)))) > 1e-6:
        raise InputError("wave_direction", f"no head-sea (π) direction in the data, got {directions.tolist()}")
    return ds.isel(wave_direction=i)


def _excitation(ds: xr.Dataset) -> xr.DataArray:
    if "excitation_force" in ds:
        return ds["excitation_force"]
    if "Froude_Krylov_force" in ds and "diffraction_force" in ds:
        return ds["Froude_Krylov_force"] + ds["diffraction_force"]
    raise InputError("excitation_force", "the Capytaine dataset has no excitation (solve diffraction problems too)")


def from_capytaine(datasets: Sequence[xr.Dataset], attrs: Mapping[str, object],
                   inertia_matrix: np.ndarray | None = None,
                   hydrostatic_stiffness: np.ndarray | None = None) -> xr.Dataset:
    """Stack Capytaine datasets (one per forward speed) into a ridecontrol hydrodynamic dataset.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset
        Outputs of :func:`capytaine.assemble_dataset`, each at one forward speed, all
        on the same wave frequencies, with ``Heave`` and ``Pitch`` dofs (pitch about
        the centre of gravity) and a head-sea diffraction solution.
    attrs : mapping
        Global attributes: the particulars the vessel model reads (``lwl``,
        ``lcg_from_transom``; see docs/conventions.md), the actuator layout
        (``tfoil_x``, ``tfoil_z``, ``tab_x``, ``tab_z``), ``source`` and ``history``.
    inertia_matrix, hydrostatic_stiffness : ndarray, shape (2, 2), optional
        Heave/pitch matrices; default: the datasets' own (Capytaine stores them
        when the body has them).

    Returns
    -------
    xarray.Dataset
        Validated dataset of the ridecontrol schema, speeds ascending.

    Raises
    ------
    InputError
        Missing dofs, excitation or head-sea direction, mismatched frequencies, or
        a result that fails :func:`ridecontrol.hydro.dataset.validate_hydro_dataset`
        (which includes the physics of :mod:`ridecontrol.hydro.physics`: the
        attributes named above, positive mass, inertia and restoring, PSD
        zero-speed damping, positive definite M + A, a stable uncontrolled vessel).
    """
    if not datasets:
        raise InputError("datasets", "give at least one Capytaine dataset")
    parts = sorted(((_speed_of(d), _head_seas(d)) for d in datasets), key=lambda p: p[0])
    omega = np.asarray(parts[0][1]["omega"].values, dtype=float)
    dofs = {"radiating_dof": list(DOFS), "influenced_dof": list(DOFS)}
    added, damping, excitation = [], [], []
    for speed, ds in parts:
        if not np.array_equal(np.asarray(ds["omega"].values, dtype=float), omega):
            raise InputError("omega", f"the dataset at {speed:g} m/s has other wave frequencies than the first")
        missing = [d for d in DOFS if d not in list(ds["radiating_dof"].values)]
        if missing:
            raise InputError("radiating_dof", f"missing {missing} at {speed:g} m/s")
        order = ("omega", "radiating_dof", "influenced_dof")
        added.append(ds["added_mass"].sel(dofs).squeeze(drop=True).transpose(*order).values)
        damping.append(ds["radiation_damping"].sel(dofs).squeeze(drop=True).transpose(*order).values)
        excitation.append(_excitation(ds).sel(influenced_dof=list(DOFS)).squeeze(drop=True)
                          .transpose("omega", "influenced_dof").values)
    first = parts[0][1]
    matrices = {}
    for name, given in (("inertia_matrix", inertia_matrix), ("hydrostatic_stiffness", hydrostatic_stiffness)):
        if given is not None:
            matrices[name] = np.asarray(given, dtype=float)
        elif name in first:
            matrices[name] = first[name].sel(dofs).transpose("influenced_dof", "radiating_dof").values
        else:
            raise InputError(name, "not in the Capytaine dataset: pass it explicitly")
    rho = float(first["rho"].values) if "rho" in first.coords or "rho" in first else RHO_SEAWATER
    g = float(first["g"].values) if "g" in first.coords or "g" in first else GRAVITY
    ds = make_hydro_dataset([p[0] for p in parts], omega, np.stack(added), np.stack(damping), np.stack(excitation),
                            matrices["inertia_matrix"], matrices["hydrostatic_stiffness"], dict(attrs), rho=rho, g=g)
    return validate_hydro_dataset(ds, source="from_capytaine")
