"""Import of MSS toolbox vessel structures (.mat) and the built-in S175 (VERES) checked against VERES's own data."""

import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.io import savemat

from helpers.paths import s175_mat
from ridecontrol.errors import DataFileError, InputError
from ridecontrol.hydro.dataset import load_hydro_dataset
from ridecontrol.hydro.mss_import import (S175_VESSEL_FILE, build_s175_dataset, heave_pitch_from_mss, rao_errors,
                                          read_mss_vessel, shift_to_cg, stf_coupling_errors, to_hydro_dataset)
from ridecontrol.vessel.vessel import Vessel, builtin_data_path, load_vessel

RAO_TOLERANCE = 0.03  # of each curve's peak (issue 11)
STF_TOLERANCE = 0.03  # of each coefficient's peak (issue 11)


def _mss_dir() -> Path | None:
    """``shared/data/mss-vessels`` next to the repository (``../shared``) or next to a parent folder."""
    found = s175_mat()
    return None if found is None else found.parent


MSS_DIR = _mss_dir()
needs_data = pytest.mark.needs_s175_mat


# ------------------------------------------------------------------ a small synthetic MSS structure
def _synthetic(x_g: float = -2.0, nan_in: str | None = None) -> SimpleNamespace:
    """Two speeds, three frequencies, headings 0 and π; Fossen axes about CO with the CG at x_g."""
    m, i55, c33, c35, c55 = 1.0e6, 4.0e8, 2.0e6, 3.0e6, 5.0e8
    mrb = np.diag([m, m, m, 1e7, i55 + m * x_g**2, i55 + m * x_g**2])
    mrb[2, 4] = mrb[4, 2] = -m * x_g
    w = np.array([0.4, 0.8, 1.2])
    a = np.zeros((6, 6, 3, 2))
    a[2, 2] = 5e5
    a[4, 4] = 2e8
    a[2, 4] = a[4, 2] = 1e6
    b = 0.5 * a
    c = np.zeros((6, 6, 3, 2))
    c[2, 2], c[2, 4], c[4, 2], c[4, 4] = c33, c35, c35, c55
    amp = np.zeros(6, dtype=object)
    phase = np.zeros(6, dtype=object)
    for d in range(6):
        amp[d] = np.ones((3, 2, 10)) * (d + 1.0)
        phase[d] = np.full((3, 2, 10), 0.3)
    rao = SimpleNamespace(amp=amp, phase=phase, w=w)
    main = SimpleNamespace(Lpp=100.0, B=10.0, T=4.0, rho=1025.0, g=9.81, m=m, CG=np.array([x_g, 0.0, 5.0]))
    v = SimpleNamespace(main=main, MRB=mrb, A=a, B=b, C=c, freqs=w, headings=np.array([0.0, np.pi]),
                        velocities=np.array([0.0, 5.0]), forceRAO=rao, motionRAO=rao)
    if nan_in is not None:
        bad = getattr(v, nan_in).copy()
        bad.flat[0] = np.nan
        setattr(v, nan_in, bad)
    return v


def test_axes_and_origin_conversion_on_a_synthetic_structure():
    # Exact algebra (1e-12): CO→CG shift makes MRB diag(M, I55), heave/pitch blocks keep their Fossen signs,
    # and the phasors become −conj(amp e^{iφ}) (heave down → up, pitch bow up → bow down, e^{+iωt} → e^{−iωt}).
    data = heave_pitch_from_mss(_synthetic(x_g=-2.0))
    np.testing.assert_allclose(data.inertia, np.diag([1.0e6, 4.0e8]), rtol=1e-12, atol=1e-6)
    assert data.cg_forward_of_origin == pytest.approx(-2.0, rel=1e-12)
    c_co = np.array([[2.0e6, 3.0e6], [3.0e6, 5.0e8]])
    np.testing.assert_allclose(data.stiffness, shift_to_cg(c_co, -2.0), rtol=1e-12)
    # By hand: d = 2, C35' = C35 − d C33, C55' = C55 − 2d C35 + d² C33.
    assert data.stiffness[0, 1] == pytest.approx(3.0e6 - 2 * 2.0e6, rel=1e-12)
    assert data.stiffness[1, 1] == pytest.approx(5.0e8 - 4 * 3.0e6 + 4 * 2.0e6, rel=1e-12)
    expected = -np.conj(np.array([3.0, 5.0]) * np.exp(0.3j))
    np.testing.assert_allclose(data.excitation[1, 0], expected, rtol=1e-12)


def test_synthetic_structure_becomes_a_valid_dataset():
    # The dataset validates and stores A at ω_e = ω + ω²U/g: for constant coefficients inside the grid A is
    # unchanged (1e-12); above the grid's top (1.2 rad/s) B decays as (ω_max/ω_e)².
    data = heave_pitch_from_mss(_synthetic())
    layout = {"tfoil_x": 40.0, "tfoil_z": -3.0, "tab_x": -48.0, "tab_z": -2.0, "n_tfoils": 2, "n_tabs": 2}
    ds = to_hydro_dataset(data, {"name": "synthetic", "lwl": 100.0, "lcg_from_transom": 48.0, **layout,
                                 "source": "test", "history": "test"})
    a33 = ds["added_mass"].sel(radiating_dof="Heave", influenced_dof="Heave").values
    np.testing.assert_allclose(a33, 5e5, rtol=1e-12)
    we = ds["encounter_omega"].values[1]
    b33 = ds["radiation_damping"].sel(radiating_dof="Heave", influenced_dof="Heave").values[1]
    np.testing.assert_allclose(b33, 2.5e5 * np.minimum(1.0, 1.2 / we) ** 2, rtol=1e-12)


@pytest.mark.parametrize("field", ["A", "MRB", "freqs"])
def test_nan_in_a_field_is_refused_naming_it(field):
    with pytest.raises(DataFileError, match=rf":{field}: contains 1 NaN"):
        heave_pitch_from_mss(_synthetic(nan_in=field), source="x.mat")


@pytest.mark.parametrize("field", ["forceRAO", "C", "velocities"])
def test_missing_field_is_refused_naming_it(field):
    v = _synthetic()
    delattr(v, field)
    with pytest.raises(DataFileError, match=rf"x.mat:{field}: required field is missing"):
        heave_pitch_from_mss(v, source="x.mat")


def test_heading_not_stored_is_refused():
    with pytest.raises(InputError, match="heading 90 deg is not stored"):
        heave_pitch_from_mss(_synthetic(), heading=np.pi / 2)


def test_mat_file_round_trip_and_bad_files(tmp_path):
    # A struct written with savemat reads back to the same converted numbers (1e-12); a .mat without the
    # 'vessel' struct and a missing file each give one DataFileError.
    v = _synthetic()
    as_dict = {k: (vars(x) if isinstance(x, SimpleNamespace) else x) for k, x in vars(v).items()}
    savemat(tmp_path / "v.mat", {"vessel": as_dict})
    back = heave_pitch_from_mss(read_mss_vessel(tmp_path / "v.mat"))
    ref = heave_pitch_from_mss(v)
    np.testing.assert_allclose(back.excitation, ref.excitation, rtol=1e-12)
    np.testing.assert_allclose(back.added_mass, ref.added_mass, rtol=1e-12)
    savemat(tmp_path / "other.mat", {"x": np.ones(3)})
    with pytest.raises(DataFileError, match="no MSS 'vessel' struct"):
        read_mss_vessel(tmp_path / "other.mat")
    with pytest.raises(DataFileError, match="file does not exist"):
        read_mss_vessel(tmp_path / "nope.mat")


# ------------------------------------------------------------------ the built-in S175 against VERES
@pytest.fixture(scope="module")
def s175():
    path = MSS_DIR / "s175.mat"
    return heave_pitch_from_mss(read_mss_vessel(path), source=str(path))


def test_builtin_s175_loads_with_its_particulars():
    # Shipped file: valid, VERES's displacement 24 609.62 t and pitch gyradius 42.0 m (s175_input.hyd), 5 speeds.
    vessel = load_vessel("s175")
    assert vessel.mass == pytest.approx(24609.62e3, rel=1e-6)
    assert vessel.particular("pitch_gyradius") == pytest.approx(42.0, rel=1e-6)
    assert vessel.speed_range == pytest.approx((0.0, 10.28889), rel=1e-6)
    assert vessel.actuator_layout.n_tfoils == 4


@needs_data
def test_shipped_s175_equals_a_fresh_import():
    # Every variable and attribute of src/ridecontrol/data/s175.nc equals a fresh import of s175.mat (1e-12).
    shipped = load_hydro_dataset(builtin_data_path("s175"))
    fresh = build_s175_dataset(MSS_DIR / "s175.mat")
    for name in fresh.variables:
        np.testing.assert_allclose(shipped[name].values, fresh[name].values, rtol=1e-12, err_msg=name) \
            if fresh[name].dtype.kind in "fc" else np.testing.assert_array_equal(shipped[name].values,
                                                                                 fresh[name].values)
    assert {k: str(v) for k, v in shipped.attrs.items()} == {k: str(v) for k, v in fresh.attrs.items()}


def test_shipped_s175_carries_its_vessel_file():
    # One source for the S175 actuators: s175.nc stores the text of data/s175.toml, so an edit of the TOML without
    # rebuilding s175.nc (scripts/build_s175.py) fails here; the position attributes are the file's (exactly).
    shipped = load_hydro_dataset(builtin_data_path("s175"))
    assert shipped.attrs["vessel_file_toml"] == S175_VESSEL_FILE.read_text(encoding="utf-8")
    layout = load_vessel("s175").actuator_layout
    assert {k: shipped.attrs[k] for k in layout.positions} == layout.positions


@needs_data
def test_s175_actuators_follow_the_vessel_file(tmp_path):
    # Moving the T-foils in the vessel file moves them in the built dataset (72.553 m -> 60.0 m) and nothing else.
    text = S175_VESSEL_FILE.read_text(encoding="utf-8").replace("x = 72.553 ", "x = 60.0 ")
    (tmp_path / "s175.toml").write_text(text, encoding="utf-8")
    ds = build_s175_dataset(MSS_DIR / "s175.mat", tmp_path / "s175.toml")
    assert ds.attrs["tfoil_x"] == 60.0 and ds.attrs["vessel_file_toml"] == text
    assert ds.attrs["tab_x"] == load_hydro_dataset(builtin_data_path("s175")).attrs["tab_x"]


@needs_data
@pytest.mark.parametrize("old, new, field", [("mass = 24609620.0", "mass = 24000000.0", "particulars.mass"),
                                             ("draft = 9.5 ", "draft = 9.0 ", "particulars.draft"),
                                             ("10.28889]", "10.5]", "speeds_ms[4]")])
def test_s175_vessel_file_must_describe_the_imported_ship(tmp_path, old, new, field):
    # A particular or speed of the vessel file that differs from s175.mat's by more than 1e-6: one error naming it.
    text = S175_VESSEL_FILE.read_text(encoding="utf-8")
    assert old in text
    (tmp_path / "s175.toml").write_text(text.replace(old, new), encoding="utf-8")
    with pytest.raises(DataFileError, match=re.escape(f"s175.toml:{field}") + ".*differs from the MSS data"):
        build_s175_dataset(MSS_DIR / "s175.mat", tmp_path / "s175.toml")


@needs_data
def test_s175_raos_reproduce_veres_motion_raos(s175):
    # VesselAtSpeed.raos (frequency-dependent path, no foil damping: VERES has no foils) vs VERES's head-sea motion RAOs:
    # heave and pitch amplitude within 3 % of each curve's peak at every stored speed.
    base = load_vessel("s175")
    vessel = Vessel(base.name, base.hydro, include_foil_damping=False)
    for i, u in enumerate(s175.speeds):
        r = vessel.at(float(u)).raos(s175.motion_omega)
        ours = np.stack([r["heave_rao"].values, r["pitch_rao"].values], axis=1)
        err = rao_errors(ours, s175.motion[i])
        assert np.all(err <= RAO_TOLERANCE), f"U = {u} m/s: heave {err[0]:.4f}, pitch {err[1]:.4f} of peak"


@needs_data
def test_stf_terms_match_veres_forward_speed_coefficients(s175):
    # Our STF terms on VERES's zero-speed A, B vs VERES's A35..B55 at each speed: within 3 % of each peak
    # (the remainder is STF's transom terms, docs/s175.md).
    for i in range(1, s175.speeds.size):
        errs = stf_coupling_errors(s175, i)
        assert max(errs.values()) <= STF_TOLERANCE, f"U = {s175.speeds[i]} m/s: {errs}"


def test_one_speed_structure_as_wamit2vessel_writes_it(tmp_path):
    # One speed (zero, as WAMIT gives): savemat/loadmat squeeze the speed axes away; the import still reads it and
    # gives the same numbers as speed 0 of the two-speed structure (1e-12).
    v = _synthetic()
    v.velocities = np.array(0.0)
    for name in ("A", "B", "C"):
        setattr(v, name, getattr(v, name)[:, :, :, 0])
    for rao in (v.forceRAO,):  # motionRAO is the same object here
        rao.amp = np.array([a[:, :, 0] for a in rao.amp] + [None], dtype=object)[:-1]
        rao.phase = np.array([p[:, :, 0] for p in rao.phase] + [None], dtype=object)[:-1]
    as_dict = {k: (vars(x) if isinstance(x, SimpleNamespace) else x) for k, x in vars(v).items()}
    savemat(tmp_path / "one.mat", {"vessel": as_dict})
    one = heave_pitch_from_mss(read_mss_vessel(tmp_path / "one.mat"))
    two = heave_pitch_from_mss(_synthetic())
    assert one.speeds.tolist() == [0.0]
    np.testing.assert_allclose(one.added_mass[0], two.added_mass[0], rtol=1e-12)
    np.testing.assert_allclose(one.excitation[0], two.excitation[0], rtol=1e-12)


def test_s175_long_wave_limits_in_our_axes():
    # Sign/phase convention check independent of VERES's own RAOs: in the longest head wave (0.105 rad/s) the
    # shipped S175 heaves with the wave (X3 = 1 ± 0.01, phase within 0.01 rad) and pitches bow down on the
    # up-slope of a wave travelling towards −x: X5/(ka) = +i within 5 % and 0.05 rad.
    vessel = Vessel("s175", load_vessel("s175").hydro, include_foil_damping=False)
    w = vessel.omega_range[0]
    r = vessel.at(0.0).raos([w])
    x3 = complex(r["heave_rao"].values[0])
    x5 = complex(r["pitch_rao"].values[0]) / (w**2 / vessel.g)
    assert abs(abs(x3) - 1.0) < 0.01 and abs(np.angle(x3)) < 0.01
    assert abs(abs(x5) - 1.0) < 0.05 and abs(np.angle(x5) - np.pi / 2) < 0.05


def test_wrong_shapes_are_refused_naming_the_field():
    # A with a third speed slot that the velocities do not have, and RAOs with fewer frequencies than 'w'.
    v = _synthetic()
    v.A = np.concatenate([v.A, v.A[..., :1]], axis=3)
    with pytest.raises(DataFileError, match=r"x.mat:A: shape must be \(6, 6, 3, 2\)"):
        heave_pitch_from_mss(v, source="x.mat")
    v = _synthetic()
    v.forceRAO = SimpleNamespace(amp=v.forceRAO.amp, phase=v.forceRAO.phase, w=np.array([0.4, 0.8, 1.2, 1.6]))
    with pytest.raises(DataFileError, match=r"x.mat:forceRAO.amp\{3\}: shape \(3, 2, 10\) does not match 4"):
        heave_pitch_from_mss(v, source="x.mat")
