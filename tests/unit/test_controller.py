"""Tests of the shared LinearController type (save/load round trip, discretisation)."""

from __future__ import annotations

import control
import numpy as np
import pytest

from helpers.random_systems import stable_system
from ridecontrol.controller import CONTROLLER_KINDS, LinearController, load_controller
from ridecontrol.errors import DataFileError, InputError


def example_controller(rng: np.random.Generator, order: int = 3) -> LinearController:
    """A random stable 2×2 controller (with feed-through) and nested metadata, drawn from ``rng``."""
    sys = stable_system(rng, order, 2, 2, feedthrough=1.0)
    return LinearController(sys, name="test-k", kind="mu",
                            metadata={"speed_ms": 21.09, "mu": {"rs_upper": 0.7}, "blocks": [[-1, 0]] * 2})


@pytest.mark.parametrize("order", [0, 1, 5])
def test_save_load_round_trip(tmp_path, rng, order: int) -> None:
    """A saved and re-loaded controller has bit-identical A, B, C, D (NetCDF stores float64
    exactly), the same name, kind and nested metadata; static gains (0 states) included."""
    k = example_controller(rng, order)
    path = k.save(tmp_path / "K.nc")
    k2 = load_controller(path)
    for m1, m2 in zip(k.matrices, k2.matrices):
        np.testing.assert_array_equal(m1, m2)
    assert (k2.name, k2.kind, k2.metadata) == (k.name, k.kind, k.metadata)
    w = np.logspace(-1, 1, 5)
    np.testing.assert_array_equal(k.frequency_response(w), k2.frequency_response(w))


def test_frequency_response_is_the_transfer_matrix(rng) -> None:
    """``frequency_response`` is ``C (jωI − A)⁻¹ B + D`` laid out [frequency, demand, measurement]
    (checked against a direct solve at each frequency, relative 1e-10)."""
    k = example_controller(rng, 4)
    a, b, c, d = k.matrices
    w = np.logspace(-2, 2, 7)
    direct = np.array([c @ np.linalg.solve(1j * wi * np.eye(4) - a, b) + d for wi in w])
    np.testing.assert_allclose(k.frequency_response(w), direct, rtol=1e-10, atol=1e-12)


def test_tustin_discretisation_preserves_dc_gain_and_stability(rng) -> None:
    """Tustin maps the left half plane into the unit disc and s = 0 to z = 1, so the discrete
    controller is stable and has the same DC gain (relative 1e-10)."""
    k = example_controller(rng, 4)
    kd = k.discretize(0.05)
    assert kd.dt == pytest.approx(0.05)
    assert np.all(np.abs(np.linalg.eigvals(kd.A)) < 1.0)
    np.testing.assert_allclose(kd.dcgain(), k.system.dcgain(), rtol=1e-10)


def test_bad_inputs_rejected(tmp_path, rng) -> None:
    """Wrong sizes, a discrete system, an unknown kind (also "hinf", which nothing produces) or a
    non-positive step raise InputError; a foreign NetCDF file raises DataFileError."""
    assert "hinf" not in CONTROLLER_KINDS
    with pytest.raises(InputError, match="system"):
        LinearController(stable_system(rng, 2, 1, 2), name="x", kind="pd")
    with pytest.raises(InputError, match="system"):
        LinearController(control.ss(0.5, [[1, 0]], [[1], [0]], np.zeros((2, 2)), 0.1), name="x", kind="pd")
    for kind in ("lqr", "hinf"):
        with pytest.raises(InputError, match="kind"):
            LinearController(stable_system(rng, 2, 2, 2), name="x", kind=kind)
    with pytest.raises(InputError, match="dt"):
        example_controller(rng).discretize(0.0)
    import xarray as xr
    xr.Dataset({"x": ("a", [1.0])}).to_netcdf(tmp_path / "other.nc", engine="netcdf4")
    with pytest.raises(DataFileError):
        load_controller(tmp_path / "other.nc")
    with pytest.raises(DataFileError):
        load_controller(tmp_path / "missing.nc")
