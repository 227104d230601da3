"""A user's own Capytaine results become a ridecontrol vessel (SPEC §3: data can be dropped in)."""

import numpy as np
import pytest

from ridecontrol.errors import InputError
from ridecontrol.hydro.capytaine_import import from_capytaine
from ridecontrol.vessel.vessel import Vessel

pytestmark = pytest.mark.needs_capytaine

ATTRS = {"lwl": 10.0, "lcg_from_transom": 5.0, "tfoil_x": 3.0, "tfoil_z": -1.5, "tab_x": -5.0, "tab_z": -1.0,
         "source": "capytaine box (test)", "history": "tests/unit/hydro/test_capytaine_import.py"}


@pytest.fixture(scope="module")
def capytaine_results(capytaine):
    cpt = capytaine
    mesh = cpt.mesh_parallelepiped(size=(10.0, 3.0, 2.0), center=(0, 0, -0.5), resolution=(10, 4, 4)).immersed_part()
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(only=["Heave", "Pitch"], rotation_center=(0, 0, 0)),
                            center_of_mass=(0, 0, 0))
    body.inertia_matrix = body.compute_rigid_body_inertia(rho=1025.0)
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=1025.0)
    solver = cpt.BEMSolver()
    out = []
    for speed in (1.0, 0.0):  # deliberately unsorted
        problems = [cpt.RadiationProblem(body=body, omega=w, radiating_dof=d, forward_speed=speed,
                                         wave_direction=np.pi, rho=1025.0) for w in (0.8, 1.2, 1.6) for d in body.dofs]
        problems += [cpt.DiffractionProblem(body=body, omega=w, wave_direction=np.pi, forward_speed=speed, rho=1025.0)
                     for w in (0.8, 1.2, 1.6)]
        out.append(cpt.assemble_dataset(solver.solve_all(problems, progress_bar=False)))
    return out


def test_capytaine_datasets_become_a_vessel(capytaine_results):
    # The stacked data keep Capytaine's numbers exactly: A33 at each speed and frequency, the excitation, and
    # ω_e = ω + ω²U/g (which Capytaine also stores).
    ds = from_capytaine(capytaine_results, ATTRS)
    np.testing.assert_array_equal(ds["forward_speed"].values, [0.0, 1.0])
    src = capytaine_results[0]  # U = 1
    np.testing.assert_allclose(ds["added_mass"].sel(forward_speed=1.0, radiating_dof="Heave", influenced_dof="Heave"),
                               src["added_mass"].sel(radiating_dof="Heave", influenced_dof="Heave").squeeze(),
                               rtol=1e-12)
    np.testing.assert_allclose(ds["excitation_force"].sel(forward_speed=1.0, influenced_dof="Pitch"),
                               src["excitation_force"].sel(influenced_dof="Pitch").squeeze(), rtol=1e-12)
    np.testing.assert_allclose(ds["encounter_omega"].sel(forward_speed=1.0),
                               np.ravel(src["encounter_omega"].values), rtol=1e-12)
    vessel = Vessel("box", ds, include_foil_damping=False)
    assert vessel.at(0.5).coefficients(1.0).added_mass.shape == (2, 2)


def test_missing_head_seas_is_refused(capytaine_results):
    beam = capytaine_results[1].assign_coords(wave_direction=[np.pi / 2])
    with pytest.raises(InputError, match="wave_direction"):
        from_capytaine([beam], ATTRS)
