"""Hydrodynamic dataset schema, I/O and interpolation (synthetic data, no BEM)."""

from __future__ import annotations

import numpy as np
import pytest

from ridecontrol.errors import DataFileError, InputError
from ridecontrol.hydro.dataset import (
    encounter_frequency,
    excitation,
    load_hydro_dataset,
    make_hydro_dataset,
    radiation_coefficients,
    save_hydro_dataset,
    validate_hydro_dataset,
)

SPEEDS = np.array([0.0, 5.0, 10.0])
OMEGA = np.linspace(0.3, 2.0, 12)
G = 9.81

# Coefficients linear in (ω_e, U) with A35 != A53, so that linear interpolation is
# exact and a transposed [k, j] index would be caught.
A0 = np.array([[1.0e5, 2.0e5], [3.0e5, 4.0e7]])      # [k, j]
A_W = np.array([[1.0e4, -2.0e4], [5.0e3, 1.0e6]])    # per rad/s
A_U = np.array([[0.0, 1.0e3], [-1.0e3, 2.0e5]])      # per m/s


def linear_added_mass(we: float, u: float) -> np.ndarray:
    """A_kj(ω_e, U) of the synthetic dataset, indexed [k, j]."""
    return A0 + A_W * we + A_U * u


def linear_excitation(w: float, u: float) -> np.ndarray:
    """[F3, F5](ω, U) of the synthetic dataset."""
    return np.array([(1.0 + 2.0j) * 1e6 * w + 1e4 * u, (3.0 - 1.0j) * 1e7 * w - 1j * 1e5 * u])


def synthetic_dataset():
    we = np.stack([encounter_frequency(OMEGA, u, G) for u in SPEEDS])
    added = np.empty((SPEEDS.size, OMEGA.size, 2, 2))
    for i, u in enumerate(SPEEDS):
        for j, w in enumerate(we[i]):
            added[i, j] = linear_added_mass(w, u).T  # stored [radiating j, influenced k]
    damping = np.abs(added) * 0.1
    forces = np.array([[linear_excitation(w, u) for w in OMEGA] for u in SPEEDS])
    # The vessel attributes every loader now requires (docs/guarantees.md).
    attrs = {"source": "synthetic test data", "history": "created by the test", "lwl": 85.66,
             "lcg_from_transom": 39.0, "tfoil_x": 32.0, "tfoil_z": -4.1, "tab_x": -39.0, "tab_z": -2.6}
    return make_hydro_dataset(SPEEDS, OMEGA, added, damping, forces, np.diag([7.4e5, 3.7e8]),
                              np.diag([5e6, 2e9]), attrs, rho=1025.0, g=G)


def test_encounter_frequency_head_seas():
    """ω_e = ω + ω²U/g: at ω = 1 rad/s, U = 9.81 m/s the encounter frequency is exactly 2 rad/s."""
    assert encounter_frequency(np.array([1.0]), 9.81, 9.81)[0] == pytest.approx(2.0, rel=1e-12)


def test_radiation_coefficients_recover_linear_data_and_index_order():
    """Linear interpolation is exact for data linear in ω_e and U (rel. 1e-10), at a speed and
    encounter frequency between the stored ones; the result is indexed [influenced k, radiating j]."""
    ds = synthetic_dataset()
    a, b = radiation_coefficients(ds, 1.234, 7.5)
    assert np.allclose(a, linear_added_mass(1.234, 7.5), rtol=1e-10)
    assert a[0, 1] != pytest.approx(a[1, 0])
    assert np.all(b >= 0)


def test_excitation_recovers_linear_data():
    """Complex excitation, linear in ω and U, is reproduced exactly (rel. 1e-10) between grid points."""
    ds = synthetic_dataset()
    f = excitation(ds, np.array([0.55, 1.7]), 2.5)
    expected = np.array([linear_excitation(0.55, 2.5), linear_excitation(1.7, 2.5)])
    assert f.shape == (2, 2)
    assert np.allclose(f, expected, rtol=1e-10)


def test_out_of_range_requests_name_the_field_and_range():
    """Outside the data: InputError naming forward_speed / encounter_omega / omega; extrapolate=True clamps
    to the nearest stored value (U = 12 m/s gives the U = 10 m/s data)."""
    ds = synthetic_dataset()
    with pytest.raises(InputError, match=r"forward_speed: 12 m/s is outside the data range \[0, 10\]"):
        radiation_coefficients(ds, 1.0, 12.0)
    with pytest.raises(InputError, match="encounter_omega"):
        radiation_coefficients(ds, 0.1, 5.0)
    with pytest.raises(InputError, match="omega"):
        excitation(ds, np.array([2.5]), 5.0)
    clamped, _ = radiation_coefficients(ds, 1.0, 12.0, extrapolate=True)
    assert np.allclose(clamped, radiation_coefficients(ds, 1.0, 10.0)[0])


def test_save_load_round_trip_keeps_complex_values_and_attrs(tmp_path):
    """Writing and reading back gives identical complex excitation (exact) and the attributes."""
    ds = synthetic_dataset()
    path = save_hydro_dataset(ds, tmp_path / "h.nc")
    back = load_hydro_dataset(path)
    assert back["excitation_force"].dtype.kind == "c"
    assert np.array_equal(back["excitation_force"].values, ds["excitation_force"].values)
    assert np.array_equal(back["added_mass"].values, ds["added_mass"].values)
    assert back.attrs["source"] == "synthetic test data"
    assert back["added_mass"].attrs["units"].startswith("kg")


def test_nan_anywhere_is_reported_with_file_and_variable(tmp_path):
    """A NaN in radiation_damping raises DataFileError whose field is '<path>:radiation_damping'."""
    ds = synthetic_dataset()
    path = tmp_path / "bad.nc"
    ds.to_netcdf(path, engine="netcdf4", auto_complex=True)
    bad = ds.copy(deep=True)
    bad["radiation_damping"].values[1, 3, 0, 1] = np.nan
    bad.to_netcdf(path, engine="netcdf4", auto_complex=True)
    with pytest.raises(DataFileError) as err:
        load_hydro_dataset(path)
    assert err.value.field == f"{path}:radiation_damping"
    assert "NaN" in err.value.message


@pytest.mark.parametrize("mutate, field", [
    (lambda ds: ds.drop_vars("excitation_force"), "excitation_force"),
    (lambda ds: ds.assign_coords(omega=ds["omega"].values[::-1]), "omega"),
    (lambda ds: ds.assign_coords(forward_speed=np.array([0.0, 5.0, 5.0])), "forward_speed"),
])
def test_schema_violations_are_rejected(mutate, field):
    """Missing variable, decreasing omega, repeated speed: each names its field."""
    with pytest.raises(DataFileError) as err:
        validate_hydro_dataset(mutate(synthetic_dataset()), source="x.nc")
    assert err.value.field == f"x.nc:{field}"


def test_negative_diagonal_damping_is_rejected():
    """Radiation damping B33 < 0 would inject energy: rejected."""
    ds = synthetic_dataset()
    ds["radiation_damping"].values[0, 2, 0, 0] = -1.0e4
    with pytest.raises(DataFileError, match="Heave-Heave damping must be >= 0"):
        validate_hydro_dataset(ds)


def test_missing_file_is_a_data_file_error(tmp_path):
    """A path that does not exist raises DataFileError naming the path."""
    with pytest.raises(DataFileError, match="does not exist"):
        load_hydro_dataset(tmp_path / "nope.nc")
