"""Shared test fixtures.

``synthetic_hydro`` is a small hydrodynamic dataset in ridecontrol's format with
analytic, physically plausible coefficients (not the wpc86 data), so that the
vessel, simulation and CLI code can be tested independently of the BEM build.
"""

from __future__ import annotations

import os
import zlib

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI does (ridecontrol.cli.main)

import numpy as np
import pytest
import xarray as xr

from ridecontrol.constants import GRAVITY, RHO_SEAWATER



@pytest.fixture
def rng(request) -> np.random.Generator:
    """A generator seeded from the test's own id: the same draws whatever the run order or global seed.

    Every test that draws random numbers takes this fixture (pytest-randomly shuffles the
    order and reseeds the global generators on each run), so a failure reproduces by name.
    """
    return np.random.default_rng(zlib.crc32(request.node.nodeid.encode()))

def make_synthetic_hydro(speeds=(0.0, 10.0, 21.1), n_omega: int = 60) -> xr.Dataset:
    """A 740 t, 85.66 m catamaran-like heave/pitch dataset with analytic coefficients.

    Added mass and damping vary smoothly with encounter frequency; excitation
    is a Froude–Krylov-like force with the long-wave limit F3 → C33, F5 → ik·C55
    (so heave RAO → 1 and pitch RAO/(k a) → 1 as ω → 0).
    """
    mass, lwl = 740.0e3, 85.66
    i55 = mass * (0.26 * lwl) ** 2
    c33 = RHO_SEAWATER * GRAVITY * 2 * 0.78 * lwl * 4.2
    c55 = c33 * lwl**2 / 14.0
    omega = np.linspace(0.15, 2.2, n_omega)
    speeds = np.asarray(speeds, dtype=float)
    we = omega[None, :] + omega[None, :] ** 2 * speeds[:, None] / GRAVITY
    a33 = mass * (0.8 + 0.4 / (1 + we**2))
    a55 = i55 * (0.8 + 0.4 / (1 + we**2))
    b33 = 2 * 0.25 * np.sqrt(c33 * (mass + a33)) * we / (1 + 0.2 * we**2)
    b55 = 2 * 0.25 * np.sqrt(c55 * (i55 + a55)) * we / (1 + 0.2 * we**2)
    a35 = -0.05 * lwl * a33 + speeds[:, None] * 0.0
    b35 = -0.05 * lwl * b33
    added = np.stack([np.stack([a33, a35], -1), np.stack([a35, a55], -1)], -1)
    damping = np.stack([np.stack([b33, b35], -1), np.stack([b35, b55], -1)], -1)
    k = omega**2 / GRAVITY
    attenuation = np.exp(-k * 2.6) * np.sinc(k * lwl / (2 * np.pi) * 0.6)
    f3 = c33 * attenuation
    f5 = 1j * k * c55 * attenuation
    exc = np.broadcast_to(np.stack([f3, f5], -1), (len(speeds), n_omega, 2)).astype(complex)
    dofs = ["Heave", "Pitch"]
    ds = xr.Dataset(
        {
            # added[s, w, k, j] with k influenced, j radiating → dims order (radiating, influenced) swapped below
            "added_mass": (("forward_speed", "omega", "radiating_dof", "influenced_dof"),
                           np.swapaxes(added, -1, -2), {"units": "kg, kg m, kg m^2"}),
            "radiation_damping": (("forward_speed", "omega", "radiating_dof", "influenced_dof"),
                                  np.swapaxes(damping, -1, -2), {"units": "N s/m, N s, N m s"}),
            "excitation_force": (("forward_speed", "omega", "influenced_dof"), exc, {"units": "N/m, N m/m"}),
            "inertia_matrix": (("influenced_dof", "radiating_dof"), np.diag([mass, i55]), {"units": "kg, kg m^2"}),
            "hydrostatic_stiffness": (("influenced_dof", "radiating_dof"), np.diag([c33, c55]),
                                      {"units": "N/m, N, N m"}),
        },
        coords={
            "forward_speed": ("forward_speed", speeds, {"units": "m/s"}),
            "omega": ("omega", omega, {"units": "rad/s"}),
            "encounter_omega": (("forward_speed", "omega"), we, {"units": "rad/s"}),
            "radiating_dof": dofs, "influenced_dof": dofs,
        },
        attrs={"name": "synthetic", "lwl": lwl, "lcg_from_transom": 39.0, "rho": RHO_SEAWATER, "g": GRAVITY,
               "wave_direction": float(np.pi), "tfoil_x": 32.0, "tfoil_z": -4.1, "tab_x": -39.0, "tab_z": -2.6,
               "n_tfoils": 2, "n_tabs": 2, "source": "analytic test fixture (tests/conftest.py)",
               "history": "made by tests/conftest.py:make_synthetic_hydro"},
    )
    return ds


@pytest.fixture(scope="session")
def synthetic_hydro() -> xr.Dataset:
    """The synthetic dataset (session-scoped; do not modify)."""
    return make_synthetic_hydro()


@pytest.fixture(scope="session")
def synthetic_hydro_file(tmp_path_factory, synthetic_hydro) -> str:
    """The synthetic dataset written to a NetCDF file."""
    from ridecontrol.io import write_netcdf

    path = tmp_path_factory.mktemp("hydro") / "synthetic.nc"
    write_netcdf(synthetic_hydro, path)
    return str(path)
