"""Statistics of a simulation record as a labelled Dataset."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..model.dofs import MOTIONS
from .motions import peak, rms, significant_double_amplitude, vertical_acceleration_at
from .msi import msi_from_record

__all__ = ["BASE_QUANTITIES", "POINTS", "STATISTICS", "motion_statistics", "record_quantities"]

BASE_QUANTITIES: tuple[str, ...] = (*MOTIONS, *(f"{m}_{rate}" for rate in ("velocity", "acceleration")
                                                for m in MOTIONS))
POINTS: tuple[str, ...] = ("bow", "cg", "stern")
STATISTICS: tuple[str, ...] = ("rms", "significant", "peak")


def _point_positions(ds: xr.Dataset) -> dict[str, float]:
    return {"bow": float(ds.attrs["x_bow"]), "cg": 0.0, "stern": float(ds.attrs["x_stern"])}


def record_quantities(ds: xr.Dataset, start_time: float = 0.0) -> dict[str, tuple[np.ndarray, str]]:
    """Records of the motion quantities (incl. vertical accelerations at bow/CG/stern) after ``start_time``.

    Parameters
    ----------
    ds : xarray.Dataset
        Simulation result with the motion variables and ``x_bow``/``x_stern`` attributes.
    start_time : float
        Discard samples before this time [s] (start-up transient).

    Returns
    -------
    dict
        name → (samples, units).
    """
    part = ds.sel(time=slice(start_time, None))
    out = {name: (part[name].values, part[name].attrs["units"]) for name in BASE_QUANTITIES}
    for label, x in _point_positions(ds).items():
        acc = vertical_acceleration_at(part["heave_acceleration"].values, part["pitch_acceleration"].values, x)
        out[f"vertical_acceleration_{label}"] = (acc, "m/s^2")
    return out


def motion_statistics(ds: xr.Dataset, start_time: float = 0.0) -> xr.Dataset:
    """RMS, significant (4σ) and peak values of every motion quantity, and MSI at bow, CG and stern.

    Parameters
    ----------
    ds : xarray.Dataset
        Simulation result.
    start_time : float
        Discard samples before this time [s].

    Returns
    -------
    xarray.Dataset
        ``value(quantity, statistic)`` with a ``units(quantity)`` coordinate, and
        ``msi(point)`` [%].
    """
    records = record_quantities(ds, start_time)
    names = list(records)
    funcs = (rms, significant_double_amplitude, peak)
    values = np.array([[f(records[n][0]) for f in funcs] for n in names])
    dt = float(ds["time"].values[1] - ds["time"].values[0])
    msi = np.array([msi_from_record(records[f"vertical_acceleration_{p}"][0], dt) for p in POINTS])
    return xr.Dataset(
        {"value": (("quantity", "statistic"), values, {"long_name": "statistic of the record"}),
         "msi": ("point", msi, {"units": "%", "long_name": "motion sickness incidence, 2 h exposure"})},
        coords={"quantity": names, "statistic": list(STATISTICS), "point": list(POINTS),
                "units": ("quantity", [records[n][1] for n in names])},
        attrs={"start_time": float(start_time), "controller": ds.attrs.get("controller", "")},
    )
