"""wpc86 hull form and mesh, STF forward-speed terms, hemisphere validation, coarse build."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from ridecontrol.constants import GRAVITY, RHO_SEAWATER
from ridecontrol.errors import MissingDependencyError
from ridecontrol.hydro.forward_speed import stf_excitation, stf_radiation
from ridecontrol.hydro.mesh import catamaran_body, fit_demihull_form, form_lcb, form_volume, form_waterplane_moments
from ridecontrol.model.particulars import WPC86


@pytest.fixture(scope="module")
def coarse_model():
    """The wpc86 body at 1.5 m panels (about 700 hull panels; built in about a second)."""
    return catamaran_body(WPC86, 1.5)


def test_form_fit_matches_displacement_and_lcb():
    """The fitted demihull pair displaces 740 t / ρ (rel. 1e-8) with LCB at x = 0 (|x| < 1e-6 m),
    and its block coefficient is a slender-demihull value (0.3-0.5)."""
    form = fit_demihull_form(WPC86)
    assert 2.0 * form_volume(form) == pytest.approx(WPC86.mass / RHO_SEAWATER, rel=1e-8)
    assert abs(form_lcb(form)) < 1e-6
    cb = form_volume(form) / (form.length * form.beam * form.draft)
    assert 0.3 < cb < 0.5


@pytest.mark.needs_capytaine
def test_mesh_displacement_lcb_and_closure(coarse_model):
    """Mesh ρ∇ within 0.5 % of 740 t, LCB within 0.1 m of the CG, and the three divergence-theorem
    volumes ∫x n_x, ∫y n_y, ∫z n_z agree within 0.5 % (a closed, outward-oriented surface)."""
    body = coarse_model.body
    assert body.mass == pytest.approx(WPC86.mass, rel=5e-3)
    assert abs(coarse_model.centre_of_buoyancy[0]) < 0.1
    volumes = np.asarray(body.mesh.volumes)
    assert np.ptp(volumes) / np.mean(volumes) < 5e-3


@pytest.mark.needs_capytaine
def test_hydrostatic_stiffness_matches_waterplane_integrals(coarse_model):
    """C33 = ρgA_wp, C35 = −ρg∫x dA, C55 = ρg∫x² dA + ρg∇(z_B − z_G) (pitch bow-down positive),
    from the exact form integrals, agree with Capytaine's mesh hydrostatics within 1 %."""
    form = coarse_model.form
    area, first, second = form_waterplane_moments(form)
    rg = RHO_SEAWATER * GRAVITY
    volume = coarse_model.mesh_volume
    z_b = coarse_model.centre_of_buoyancy[2]
    c = np.asarray(coarse_model.body.hydrostatic_stiffness.values)
    assert c[0, 0] == pytest.approx(2.0 * rg * area, rel=1e-2)
    assert c[0, 1] == pytest.approx(-2.0 * rg * first, rel=1e-2)
    assert c[1, 1] == pytest.approx(2.0 * rg * second + rg * volume * (z_b - WPC86.z_cg), rel=1e-2)


def test_stf_zero_speed_is_identity_and_timman_newman_antisymmetry():
    """STF at U = 0 returns A⁰, B⁰. At U > 0 the cross-coupling asymmetry obeys the Timman–Newman
    relations of STF: A35 − A53 = −2U B33⁰/ω², B35 − B53 = 2U A33⁰ (rel. 1e-12); A55, B55 grow by U²/ω²·(A33⁰, B33⁰)."""
    a0 = np.array([[[6e5, 2e6], [2e6, 2e8]]])
    b0 = np.array([[[3e5, 1e6], [1e6, 9e7]]])
    we = np.array([1.3])
    a, b = stf_radiation(a0, b0, we, 0.0)
    assert np.array_equal(a, a0) and np.array_equal(b, b0)
    u = 15.0
    a, b = stf_radiation(a0, b0, we, u)
    assert a[0, 0, 1] - a[0, 1, 0] == pytest.approx(-2 * u * b0[0, 0, 0] / we[0] ** 2, rel=1e-12)
    assert b[0, 0, 1] - b[0, 1, 0] == pytest.approx(2 * u * a0[0, 0, 0], rel=1e-12)
    assert a[0, 1, 1] - a0[0, 1, 1] == pytest.approx(u**2 / we[0] ** 2 * a0[0, 0, 0], rel=1e-12)
    assert b[0, 1, 1] - b0[0, 1, 1] == pytest.approx(u**2 / we[0] ** 2 * b0[0, 0, 0], rel=1e-12)
    assert a[0, 0, 0] == a0[0, 0, 0] and b[0, 0, 0] == b0[0, 0, 0]


def test_stf_excitation_pitch_term():
    """F(U) = FK + FD with F5 += U/(iω_e)·F3ᴰ (STF for e^{−iωt}); U = 0 gives FK + FD exactly."""
    fk = np.array([[1e6 + 2e5j, 3e7 - 1e6j]])
    fd = np.array([[2e5 - 1e5j, -4e6 + 2e6j]])
    we = np.array([2.0])
    assert np.array_equal(stf_excitation(fk, fd, we, 0.0), fk + fd)
    f = stf_excitation(fk, fd, we, 10.0)
    assert f[0, 0] == fk[0, 0] + fd[0, 0]
    assert f[0, 1] == pytest.approx(fk[0, 1] + fd[0, 1] + 10.0 / (2.0j) * fd[0, 0], rel=1e-12)


def test_missing_capytaine_is_one_error_naming_the_bem_extra(monkeypatch):
    """Without Capytaine a BEM path raises MissingDependencyError naming the package and the bem extra."""
    monkeypatch.setitem(sys.modules, "capytaine", None)  # a None entry makes the import fail
    with pytest.raises(MissingDependencyError, match=r'capytaine.*pip install "ridecontrol\[bem\]"'):
        catamaran_body(WPC86, 1.5)


@pytest.mark.needs_capytaine
def test_hemisphere_heave_against_hulme_1982():
    """Floating hemisphere, deep water, heave: μ = A33/(ρ⅔πR³) and λ = B33/(ρ⅔πR³ω) within 3 % of
    Hulme (1982, JFM 121, Table 1) at KR = 0.5, 1.0, 2.0 (mesh 24×48 before clipping, with a lid)."""
    from ridecontrol.hydro.hemisphere import hemisphere_heave

    for row in hemisphere_heave((0.5, 1.0, 2.0)):
        assert abs(row.added_mass_error) < 0.03, row
        assert abs(row.damping_error) < 0.03, row


@pytest.mark.needs_capytaine
def test_coarse_build_produces_a_valid_dataset(tmp_path):
    """The coarse build (2 m panels, 8 frequencies, 2 speeds) writes a file that validates, with the
    schema's dims, a complex excitation, ρ∇ = 740 t (rel. 0.5 %) and non-negative diagonal damping."""
    from ridecontrol.hydro.build import BuildSettings, build_hydro_dataset
    from ridecontrol.hydro.dataset import load_hydro_dataset, save_hydro_dataset

    ds = build_hydro_dataset(BuildSettings.coarse(), progress_bar=False)
    back = load_hydro_dataset(save_hydro_dataset(ds, tmp_path / "coarse.nc"))
    assert dict(back.sizes) == {"forward_speed": 2, "omega": 8, "radiating_dof": 2, "influenced_dof": 2}
    assert back["excitation_force"].dtype.kind == "c"
    assert back["inertia_matrix"].values[0, 0] == pytest.approx(WPC86.mass, rel=5e-3)
    b = back["radiation_damping"].values
    assert np.all(b[..., 0, 0] >= 0) and np.all(b[..., 1, 1] >= 0)
    assert back.attrs["tfoil_x"] == pytest.approx(32.0)


@pytest.mark.needs_capytaine
def test_haskind_diffraction_equals_direct_diffraction_at_zero_speed(coarse_model):
    """Green's second identity: iωρ∫ψ_k ∂φ0/∂n dS (radiation potentials, Haskind form) equals the directly
    solved diffraction force at U = 0, within 3 % of its magnitude (1.5 m panels, one isolated demihull);
    and ρ∫ψ_j n_k dS = −(A_kj + i B_kj/ω) for the stored potentials (rel. 1e-6)."""
    from ridecontrol.hydro.bem import solve_zero_speed
    from ridecontrol.hydro.forward_speed import stf_diffraction
    from ridecontrol.hydro.mesh import isolated_demihull_body

    body = isolated_demihull_body(coarse_model)
    w = np.array([0.5, 1.2])
    radiation, waves = solve_zero_speed(body, w, w, progress_bar=False)
    haskind = stf_diffraction(radiation.potentials_at(w), waves.incident_normal_velocity, waves.face_areas, w,
                              RHO_SEAWATER)
    scale = np.abs(waves.diffraction).max(axis=0)
    assert np.all(np.abs(haskind - waves.diffraction) / scale < 0.03)

    n, c = body.mesh.faces_normals, body.mesh.faces_centers
    pitch_normal = (c[:, 2] - WPC86.z_cg) * n[:, 0] - c[:, 0] * n[:, 2]  # (r - r_G) x n, y-component
    normals = np.stack([n[:, 2], pitch_normal])
    projected = RHO_SEAWATER * np.einsum("wjf,kf,f->wkj", radiation.potentials, normals, waves.face_areas)
    expected = -(radiation.added_mass + 1j * radiation.damping / w[:, None, None])
    assert np.allclose(projected, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())
