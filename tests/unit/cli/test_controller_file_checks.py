"""Controller files are checked when loaded (issue 10, item 5: a mismatched matrix shape gave a traceback).

Each case damages a valid controller file (from ``LinearController.save``) in one
way; ``simulate --controller-file`` must refuse it before any work with exit 2 and
one ``error:`` line naming ``FILE:field``, leaving the working area unchanged.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from helpers.cli import assert_refused, invoke, snapshot
from helpers.controllers import damper
from ridecontrol.controller import LinearController, load_controller


def _controller() -> LinearController:
    """A stable 2-state PD-like controller (the rate damper of tests/helpers/controllers.py)."""
    return damper("damper")


def _values(name, index, value):
    def mutate(ds):
        data = ds[name].values.copy()
        data[index] = value
        return ds.assign({name: (ds[name].dims, data, ds[name].attrs)})
    return mutate


def _attrs(**changes):
    def mutate(ds):
        ds = ds.copy()
        for key, value in changes.items():
            if value is None:
                ds.attrs.pop(key)
            else:
                ds.attrs[key] = value
        return ds
    return mutate


def _unstable(ds):
    """A pole moved to +5 1/s while the file still says open_loop_stable = 1."""
    a = ds["A"].values.copy()
    a[0, 0] = 5.0
    a[0, 1:] = 0.0
    a[1:, 0] = 0.0
    return ds.assign(A=(ds["A"].dims, a))


CASES = [
    ("NaN in A", _values("A", (0, 0), np.nan), "A", "finite"),
    ("infinite C", _values("C", (1, 1), np.inf), "C", "finite"),
    ("NaN in D", _values("D", (0, 1), np.nan), "D", "finite"),
    ("missing D", lambda ds: ds.drop_vars("D"), "D", "missing"),
    ("missing B", lambda ds: ds.drop_vars("B"), "B", "missing"),
    ("non-square A", lambda ds: ds.isel(state_in=[0]), "A", "square"),
    ("D over the wrong dimensions", lambda ds: ds.assign(D=(("demand", "state"), ds["D"].values)), "D",
     "dimensions"),
    ("B with the measurement axis first", lambda ds: ds.assign(B=ds["B"].transpose()), "B", "dimensions"),
    ("B as text", lambda ds: ds.assign(B=(ds["B"].dims, np.full(ds["B"].shape, "x"))), "B", "real numbers"),
    ("swapped measurement labels", lambda ds: ds.assign_coords(measurement=["pitch", "heave"]), "measurement",
     "coordinate"),
    ("missing kind", _attrs(kind=None), "kind", "missing"),
    ("unknown kind", _attrs(kind="lqr"), "kind", "unknown controller kind"),
    ("invalid metadata JSON", _attrs(metadata_json="{not json"), "metadata_json", "JSON"),
    ("metadata not an object", _attrs(metadata_json="[1, 2]"), "metadata_json", "object"),
    ("unstable controller claiming stability", _unstable, "A", "says the controller is stable"),
]


@pytest.fixture()
def area(empty_area):
    """An empty working directory (the current directory of the command)."""
    return empty_area


def _write(ds, path):
    ds.to_netcdf(path, engine="netcdf4")
    return path


@pytest.mark.parametrize("mutate,field,text", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_simulate_refuses_a_damaged_controller_file(area, synthetic_hydro_file, mutate, field, text):
    """simulate --controller-file: exit 2, one line naming FILE:field and what is wrong; area unchanged."""
    path = _write(mutate(_controller().to_dataset()), area / "K.nc")
    before = snapshot(area)
    res = invoke(["simulate", "--vessel", synthetic_hydro_file, "--speed-kn", "30", "--duration", "200",
                  "--controller-file", path, "--output", "out/r.nc", "--no-progress"])
    assert_refused(res, field, before, area)
    assert f"{path}:{field}:" in res.output and text in res.output, res.output


@pytest.mark.parametrize("damage", ["truncated", "not NetCDF", "missing", "wrong format attribute"])
def test_unreadable_or_foreign_controller_file(area, synthetic_hydro_file, damage):
    """A truncated, foreign or missing file, or another tool's NetCDF: one error naming the file."""
    path = area / "K.nc"
    if damage != "missing":
        _controller().save(path)
        data = path.read_bytes()
        if damage == "truncated":
            path.write_bytes(data[: len(data) // 2])
        elif damage == "not NetCDF":
            path.write_bytes(b"\x89PNG\r\n" + bytes(100))
        else:
            _write(_attrs(format="someone.else/2")(_controller().to_dataset()), path)
    before = snapshot(area)
    res = invoke(["simulate", "--vessel", synthetic_hydro_file, "--speed-kn", "30", "--duration", "200",
                  "--controller-file", path, "--output", "out/r.nc", "--no-progress"])
    assert_refused(res, str(path), before, area)


def test_saved_controller_round_trips_with_its_stability_claim(tmp_path):
    """A saved stable controller records open_loop_stable = 1 and loads back with identical matrices."""
    k = _controller()
    path = k.save(tmp_path / "K.nc")
    assert xr.open_dataset(path).attrs["open_loop_stable"] == 1
    back = load_controller(path)
    for a, b in zip(k.matrices, back.matrices):
        np.testing.assert_array_equal(a, b)
