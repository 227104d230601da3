"""Hydrodynamic data files: schema, validation, I/O and interpolation.

The schema is the one of ``docs/conventions.md`` ("Hydrodynamic data file"):
Capytaine's names and dimensions plus a ``forward_speed`` dimension. Added mass
and damping are stored at the encounter frequency ``encounter_omega(U, ω)`` of
each wave frequency ω, already corrected for forward speed; the excitation is
per unit wave amplitude, relative to the wave elevation at the origin.

Interpolation is linear: in encounter frequency on each stored speed, then in
speed between the two stored speeds that bracket the request.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from ..constants import GRAVITY
from ..errors import DataFileError, InputError
from ..io import write_netcdf
from ..model.dofs import DOFS
from ..waves.encounter import encounter_frequency
from .physics import check_vessel_physics, file_error as _fail

__all__ = ["EXCITATION_DIMS", "MATRIX_DIMS", "RADIATION_DIMS", "REQUIRED_ATTRS", "REQUIRED_VARIABLES", "UNITS",
           "blend_radiation", "excitation", "load_hydro_dataset", "make_hydro_dataset", "radiation_coefficients",
           "save_hydro_dataset", "speed_bracket", "validate_hydro_dataset", "wpc86_data_path"]


RADIATION_DIMS: tuple[str, ...] = ("forward_speed", "omega", "radiating_dof", "influenced_dof")
EXCITATION_DIMS: tuple[str, ...] = ("forward_speed", "omega", "influenced_dof")
MATRIX_DIMS: tuple[str, ...] = ("influenced_dof", "radiating_dof")

REQUIRED_VARIABLES: dict[str, tuple[str, ...]] = {
    "encounter_omega": ("forward_speed", "omega"),
    "added_mass": RADIATION_DIMS,
    "radiation_damping": RADIATION_DIMS,
    "excitation_force": EXCITATION_DIMS,
    "inertia_matrix": MATRIX_DIMS,
    "hydrostatic_stiffness": MATRIX_DIMS,
}

UNITS: dict[str, str] = {
    "forward_speed": "m/s",
    "omega": "rad/s",
    "encounter_omega": "rad/s",
    "added_mass": "kg, kg m, kg m^2 (Heave-Heave, Heave-Pitch, Pitch-Pitch)",
    "radiation_damping": "N s/m, N s, N m s (Heave-Heave, Heave-Pitch, Pitch-Pitch)",
    "excitation_force": "N/m, N m/m (per metre of wave amplitude)",
    "inertia_matrix": "kg, kg m^2",
    "hydrostatic_stiffness": "N/m, N, N m",
}

REQUIRED_ATTRS: tuple[str, ...] = ("rho", "g", "wave_direction", "source", "history")

# Relative tolerance below zero accepted on diagonal damping (BEM round-off near ω → 0).
_DAMPING_TOLERANCE = 1e-6


def wpc86_data_path() -> Path:
    """Path of the shipped ``wpc86`` hydrodynamic data file (package data).

    Returns
    -------
    pathlib.Path
        ``ridecontrol/data/wpc86.nc`` inside the installed package.
    """
    return Path(__file__).resolve().parent.parent / "data" / "wpc86.nc"


def make_hydro_dataset(forward_speed: np.ndarray, omega: np.ndarray, added_mass: np.ndarray,
                       radiation_damping: np.ndarray, excitation_force: np.ndarray,
                       inertia_matrix: np.ndarray, hydrostatic_stiffness: np.ndarray,
                       attrs: dict | None = None, *, rho: float, g: float = GRAVITY) -> xr.Dataset:
    """Assemble a dataset of the ridecontrol hydrodynamic schema from arrays.

    Parameters
    ----------
    forward_speed : array_like, shape (ns,)
        Speeds [m/s], ascending.
    omega : array_like, shape (nw,)
        Wave frequencies [rad/s], ascending.
    added_mass, radiation_damping : array_like, shape (ns, nw, 2, 2)
        Indexed ``[speed, omega, radiating j, influenced k]`` (Capytaine's order).
    excitation_force : array_like, complex, shape (ns, nw, 2)
        Per unit wave amplitude.
    inertia_matrix, hydrostatic_stiffness : array_like, shape (2, 2)
        Indexed ``[influenced k, radiating j]``.
    attrs : dict, optional
        Global attributes (particulars, actuator layout, source, history, ...).
    rho, g : float
        Water density [kg/m³] and gravity [m/s²].

    Returns
    -------
    xarray.Dataset
        The dataset (not yet validated; see :func:`validate_hydro_dataset`).
    """
    speeds = np.asarray(forward_speed, dtype=float)
    freqs = np.asarray(omega, dtype=float)
    dofs = list(DOFS)
    coords = {"forward_speed": speeds, "omega": freqs, "radiating_dof": dofs, "influenced_dof": dofs}
    we = np.stack([encounter_frequency(freqs, u, g) for u in speeds])
    ds = xr.Dataset(
        {
            "encounter_omega": (("forward_speed", "omega"), we),
            "added_mass": (RADIATION_DIMS, np.asarray(added_mass, dtype=float)),
            "radiation_damping": (RADIATION_DIMS, np.asarray(radiation_damping, dtype=float)),
            "excitation_force": (EXCITATION_DIMS, np.asarray(excitation_force, dtype=complex)),
            "inertia_matrix": (MATRIX_DIMS, np.asarray(inertia_matrix, dtype=float)),
            "hydrostatic_stiffness": (MATRIX_DIMS, np.asarray(hydrostatic_stiffness, dtype=float)),
        },
        coords=coords,
    )
    ds = ds.set_coords("encounter_omega")
    for name, unit in UNITS.items():
        ds[name].attrs["units"] = unit
    ds["radiating_dof"].attrs["units"] = "-"
    ds["influenced_dof"].attrs["units"] = "-"
    ds.attrs.update({"rho": float(rho), "g": float(g), "wave_direction": float(np.pi)})
    ds.attrs.update(attrs or {})
    return ds


def _check_axis(ds: xr.Dataset, source: str, name: str, low: float, low_inclusive: bool) -> None:
    values = np.asarray(ds[name].values, dtype=float)
    if values.ndim != 1 or values.size == 0:
        raise _fail(source, name, "must be a non-empty 1-D coordinate")
    if not np.all(np.isfinite(values)):
        raise _fail(source, name, "contains NaN or infinite values")
    if np.any(np.diff(values) <= 0.0):
        raise _fail(source, name, "must be strictly increasing")
    if values[0] < low or (not low_inclusive and values[0] == low):
        bound = f"> {low:g}" if not low_inclusive else f">= {low:g}"
        raise _fail(source, name, f"values must be {bound}, got {values[0]:g}")


def validate_hydro_dataset(ds: xr.Dataset, source: str = "<memory>") -> xr.Dataset:
    """Check a dataset against the hydrodynamic schema; return it unchanged if valid.

    Checks: required variables with their dimensions, ``Heave``/``Pitch`` dof
    coordinates, strictly increasing ``omega`` (> 0) and ``forward_speed`` (≥ 0),
    2×2 matrices, every value finite, diagonal damping ≥ 0, the encounter
    frequency equal to ω + ω²U/g, a ``units`` attribute on every variable and the
    global attributes ``rho``, ``g``, ``wave_direction``, ``source``, ``history``;
    then the physics the solvers rely on (:func:`ridecontrol.hydro.physics.check_vessel_physics`:
    a safe vessel name, the vessel attributes, positive mass, inertia and restoring,
    PSD zero-speed damping, positive definite M + A, a stable uncontrolled vessel).

    Parameters
    ----------
    ds : xarray.Dataset
        Dataset to check.
    source : str
        File name (or other label) used in error messages.

    Returns
    -------
    xarray.Dataset
        ``ds`` itself.

    Raises
    ------
    DataFileError
        Naming ``source:field`` and what is wrong.
    """
    for name, dims in REQUIRED_VARIABLES.items():
        if name not in ds.variables:
            raise _fail(source, name, "required variable is missing")
        if tuple(ds[name].dims) != dims:
            raise _fail(source, name, f"dimensions must be {dims}, got {tuple(ds[name].dims)}")
    for name in ("radiating_dof", "influenced_dof"):
        if [str(v) for v in ds[name].values] != list(DOFS):
            raise _fail(source, name, f"must be {list(DOFS)}, got {list(ds[name].values)}")
    _check_axis(ds, source, "omega", 0.0, low_inclusive=False)
    _check_axis(ds, source, "forward_speed", 0.0, low_inclusive=True)
    for name in REQUIRED_VARIABLES:
        values = np.asarray(ds[name].values)
        if not np.all(np.isfinite(values)):
            n_bad = int(np.size(values) - np.count_nonzero(np.isfinite(values)))
            raise _fail(source, name, f"contains {n_bad} NaN or infinite value(s); all values must be finite")
        if "units" not in ds[name].attrs:
            raise _fail(source, name, "has no 'units' attribute")
    for name in ("inertia_matrix", "hydrostatic_stiffness"):
        if ds[name].shape != (2, 2):
            raise _fail(source, name, f"must be 2x2, got shape {ds[name].shape}")
    damping = np.asarray(ds["radiation_damping"].values)
    for i, dof in enumerate(DOFS):
        diag = damping[:, :, i, i]
        floor = -_DAMPING_TOLERANCE * max(float(np.max(np.abs(diag))), 1e-300)
        if np.min(diag) < floor:
            raise _fail(source, "radiation_damping",
                        f"diagonal {dof}-{dof} damping must be >= 0, minimum is {np.min(diag):.4g}")
    missing = [a for a in REQUIRED_ATTRS if a not in ds.attrs]
    if missing:
        raise _fail(source, "attrs", f"missing global attribute(s) {missing}")
    g = float(ds.attrs["g"])
    expected = np.stack([encounter_frequency(ds["omega"].values, u, g) for u in ds["forward_speed"].values])
    if not np.allclose(ds["encounter_omega"].values, expected, rtol=1e-6, atol=0.0):
        raise _fail(source, "encounter_omega", "must equal omega + omega^2 U / g (head seas)")
    check_vessel_physics(ds, source)
    return ds


def load_hydro_dataset(path: str | os.PathLike[str]) -> xr.Dataset:
    """Read and validate a hydrodynamic NetCDF file.

    Parameters
    ----------
    path : path-like
        File written by :func:`save_hydro_dataset` (or any file of the schema).

    Returns
    -------
    xarray.Dataset
        The data, loaded into memory (the file is closed).

    Raises
    ------
    DataFileError
        If the file is missing, unreadable or fails :func:`validate_hydro_dataset`.
    """
    p = Path(path)
    if not p.is_file():
        raise DataFileError(str(p), "file does not exist")
    try:
        with xr.open_dataset(p, engine="netcdf4", auto_complex=True) as handle:
            ds = handle.load()
    except (OSError, ValueError) as exc:
        raise DataFileError(str(p), f"cannot be read as NetCDF: {exc}") from exc
    return validate_hydro_dataset(ds, source=str(p))


def save_hydro_dataset(ds: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Validate a dataset and write it atomically (NetCDF-4; complex values round-trip).

    Complex variables are stored as the HDF5 compound type ``{r, i}`` (the
    nc-complex convention of netCDF4-python ≥ 1.7, which is also what h5py and
    h5netcdf read and write), through :func:`ridecontrol.io.write_netcdf`.

    Parameters
    ----------
    ds : xarray.Dataset
        Dataset of the schema.
    path : path-like
        NetCDF file to write (read back with :func:`load_hydro_dataset`).

    Returns
    -------
    pathlib.Path
        ``path`` as a :class:`~pathlib.Path`.
    """
    validate_hydro_dataset(ds, source=str(path))
    return write_netcdf(ds, path)


# ------------------------------------------------------------------ interpolation
def speed_bracket(ds: xr.Dataset, forward_speed: float, extrapolate: bool) -> tuple[int, int, float]:
    """Indices of the stored speeds around U and the linear weight of the upper one.

    Parameters
    ----------
    ds : xarray.Dataset
        Validated hydrodynamic dataset.
    forward_speed : float
        Ship speed U [m/s].
    extrapolate : bool
        If True, a speed outside the data is clamped to the nearest stored one
        instead of raising.

    Returns
    -------
    lo, hi : int
        Indices of the stored speeds below and above U (equal at a stored speed).
    weight : float
        Weight of ``hi`` in the linear blend, in [0, 1].
    """
    speeds = np.asarray(ds["forward_speed"].values, dtype=float)
    u = float(forward_speed)
    if not np.isfinite(u):
        raise InputError("forward_speed", f"must be finite, got {forward_speed!r}")
    if u < speeds[0] or u > speeds[-1]:
        if not extrapolate:
            raise InputError("forward_speed", f"{u:g} m/s is outside the data range "
                             f"[{speeds[0]:g}, {speeds[-1]:g}] m/s (pass extrapolate=True to clamp)")
        u = float(np.clip(u, speeds[0], speeds[-1]))
    if speeds.size == 1:
        return 0, 0, 0.0
    exact = np.flatnonzero(speeds == u)
    if exact.size:
        # A stored speed: use its own grid alone (a neighbour's grid would narrow the encounter range).
        return int(exact[0]), int(exact[0]), 0.0
    hi = int(np.clip(np.searchsorted(speeds, u, side="left"), 1, speeds.size - 1))
    lo = hi - 1
    return lo, hi, (u - speeds[lo]) / (speeds[hi] - speeds[lo])


def _interp_columns(x: np.ndarray, xp: np.ndarray, table: np.ndarray) -> np.ndarray:
    """Linear interpolation of every column of ``table`` (n, m) from abscissae xp to x (clamped at the ends)."""
    return np.stack([np.interp(x, xp, table[:, c]) for c in range(table.shape[1])], axis=-1)


def blend_radiation(ds: xr.Dataset, encounter_omega: np.ndarray, lo: int, hi: int,
                    weight: float) -> tuple[np.ndarray, np.ndarray]:
    """A(ω_e) and B(ω_e) interpolated on two stored speeds' grids, blended linearly in speed.

    On each of the stored speeds ``lo`` and ``hi`` the coefficients are interpolated
    linearly in encounter frequency (clamped at the ends of the data), then mixed as
    ``(1 − weight)·lo + weight·hi`` (the bracket of :func:`speed_bracket`).

    Parameters
    ----------
    ds : xarray.Dataset
        Validated hydrodynamic dataset.
    encounter_omega : ndarray, shape (n,)
        Encounter frequencies [rad/s].
    lo, hi : int
        Indices of the two stored speeds.
    weight : float
        Weight of ``hi``.

    Returns
    -------
    added_mass, damping : ndarray, shape (n, 2, 2)
        Indexed ``[.., influenced k, radiating j]`` = A_kj, B_kj.
    """
    we = np.asarray(encounter_omega, dtype=float)
    grid = np.asarray(ds["encounter_omega"].values, dtype=float)
    out = []
    for name in ("added_mass", "radiation_damping"):
        da = ds[name].transpose("forward_speed", "omega", "influenced_dof", "radiating_dof")
        data = np.asarray(da.values, dtype=float)
        rows = [_interp_columns(we, grid[i], data[i].reshape(grid.shape[1], 4)) for i in (lo, hi)]
        out.append(((1.0 - weight) * rows[0] + weight * rows[1]).reshape(we.size, 2, 2))
    return out[0], out[1]


def radiation_coefficients(ds: xr.Dataset, encounter_omega: float, forward_speed: float,
                           extrapolate: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Added mass and damping at one encounter frequency and speed.

    Parameters
    ----------
    ds : xarray.Dataset
        Validated hydrodynamic dataset.
    encounter_omega : float
        Encounter frequency ω_e [rad/s].
    forward_speed : float
        Ship speed [m/s].
    extrapolate : bool
        If True, requests outside the data are clamped to the nearest stored
        frequency and speed instead of raising.

    Returns
    -------
    added_mass, damping : ndarray, shape (2, 2)
        Indexed ``[influenced k, radiating j]`` = A_kj, B_kj (Heave, Pitch).

    Raises
    ------
    InputError
        ``forward_speed`` or ``encounter_omega`` outside the data, with the range.
    """
    lo, hi, weight = speed_bracket(ds, forward_speed, extrapolate)
    we = float(encounter_omega)
    if not np.isfinite(we):
        raise InputError("encounter_omega", f"must be finite, got {encounter_omega!r}")
    grid = np.asarray(ds["encounter_omega"].values, dtype=float)
    low = max(grid[lo, 0], grid[hi, 0])
    high = min(grid[lo, -1], grid[hi, -1])
    if low > high and not extrapolate:
        raise InputError("forward_speed", f"{float(forward_speed):g} m/s: the encounter frequencies of the stored "
                         f"speeds around it do not overlap; the data need more frequencies")
    if (we < low or we > high) and not extrapolate:
        raise InputError("encounter_omega", f"{we:g} rad/s is outside the data range [{low:g}, {high:g}] rad/s "
                         f"at {float(forward_speed):g} m/s (pass extrapolate=True to clamp)")
    added_mass, damping = blend_radiation(ds, np.array([we]), lo, hi, weight)
    return added_mass[0], damping[0]


def excitation(ds: xr.Dataset, omega: np.ndarray, forward_speed: float,
               extrapolate: bool = False) -> np.ndarray:
    """Complex wave excitation per unit wave amplitude at wave frequencies ω.

    Parameters
    ----------
    ds : xarray.Dataset
        Validated hydrodynamic dataset.
    omega : array_like, shape (n,)
        Wave (absolute) frequencies [rad/s].
    forward_speed : float
        Ship speed [m/s].
    extrapolate : bool
        If True, clamp requests outside the data to the nearest stored value.

    Returns
    -------
    ndarray, complex, shape (n, 2)
        ``[F3, F5]`` [N/m, N m/m], relative to the wave elevation at the origin.

    Raises
    ------
    InputError
        ``forward_speed`` or ``omega`` outside the data, with the range.
    """
    lo, hi, weight = speed_bracket(ds, forward_speed, extrapolate)
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    grid = np.asarray(ds["omega"].values, dtype=float)
    if not np.all(np.isfinite(w)):
        raise InputError("omega", "must be finite")
    if (np.min(w) < grid[0] or np.max(w) > grid[-1]) and not extrapolate:
        raise InputError("omega", f"[{np.min(w):g}, {np.max(w):g}] rad/s is outside the data range "
                         f"[{grid[0]:g}, {grid[-1]:g}] rad/s (pass extrapolate=True to clamp)")
    data = np.asarray(ds["excitation_force"].values)
    rows = []
    for i in (lo, hi):
        table = np.concatenate([data[i].real, data[i].imag], axis=1)
        values = _interp_columns(w, grid, table)
        rows.append(values[:, :2] + 1j * values[:, 2:])
    return (1.0 - weight) * rows[0] + weight * rows[1]
