"""The vessel description file: the shipped wpc86.toml gives today's numbers; bad files give one clear error."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from ridecontrol.actuators.actuator_set import ActuatorLimits, ActuatorSet
from ridecontrol.constants import PAPER_MODEL_SCALE
from ridecontrol.errors import DataFileError, InputError
from ridecontrol.model.particulars import (PAPER_MODEL_SPEEDS_MS, WPC86, WPC86_ACTUATORS, WPC86_DESCRIPTION,
                                           WPC86_FILE, WPC86_SPEEDS_MS)
from ridecontrol.model.vessel_file import read_vessel_file
from ridecontrol.model.vessel_types import ActuatorLayout, VesselParticulars

DEG = 3.141592653589793 / 180.0


def test_wpc86_file_gives_the_previous_constants_exactly():
    """The numbers of wpc86.toml equal, bit for bit, the constants that were hard-wired before the file."""
    assert WPC86 == VesselParticulars(name="wpc86", loa=90.0, lwl=85.66, beam_overall=25.96, draft=2.6,
                                      mass=740.0e3, demihull_beam=4.2, hull_spacing=21.0, lcg_from_transom=39.0,
                                      kg=5.8, pitch_gyradius=0.26 * 85.66)
    assert WPC86_ACTUATORS.positions == ActuatorLayout(tfoil_x=32.0, tfoil_z=-(2.6 + 1.5), tab_x=-39.0,
                                                       tab_z=-2.6).positions
    tf, tb = WPC86_DESCRIPTION.tfoil, WPC86_DESCRIPTION.tab
    assert (tf.area, tf.span, tf.root_chord, tf.tip_chord, tf.flap_chord_ratio) == (8.8, 4.690, 2.345, 1.407, 0.25)
    assert (tb.span, tb.chord) == (4.8, 1.1)
    assert ActuatorLimits() == ActuatorLimits((-15.0 * DEG, -15.0 * DEG, 0.0), (15.0 * DEG, 15.0 * DEG, 15.0 * DEG),
                                              (13.5 * DEG, 13.5 * DEG, 13.5 * DEG))


def test_wpc86_speeds_are_the_paper_model_speeds_at_full_scale():
    """speeds_ms of wpc86.toml is zero and the paper's model speeds × √22 to 1 mm/s."""
    assert WPC86_SPEEDS_MS == (0.0, *(round(v * PAPER_MODEL_SCALE**0.5, 3) for v in PAPER_MODEL_SPEEDS_MS))


def test_actuator_set_of_the_wpc86_file_equals_the_one_of_positions_only():
    """The actuator set of wpc86.toml's layout (with sizes and limits) equals that of its positions alone
    (sizes and limits then default to wpc86's), at full and model scale."""
    positions = ActuatorLayout(**WPC86_ACTUATORS.positions)
    assert ActuatorSet.default(21.093, layout=WPC86_ACTUATORS) == ActuatorSet.default(21.093, layout=positions)
    assert ActuatorSet.default(4.5, scale=22.0, layout=WPC86_ACTUATORS) == ActuatorSet.default(4.5, scale=22.0,
                                                                                               layout=positions)


def test_actuator_set_follows_the_vessel_file(tmp_path: Path):
    """A vessel file's T-foil area, counts and limits reach the actuator set."""
    text = BASE.replace("count = 2                # one under", "count = 4  # one under").replace(
        "fin_angle_deg = [-15.0, 15.0]", "fin_angle_deg = [-12.0, 10.0]").replace(
        "area = 8.8 ", "area = 4.4 ").replace("span = 4.69 ", "span = 2.345 ")
    (tmp_path / "v.toml").write_text(text, encoding="utf-8")
    act = ActuatorSet.default(20.0, layout=read_vessel_file(tmp_path / "v.toml").layout)
    assert (act.tfoil.count, act.tfoil.area, act.tfoil.span) == (4, 4.4, 2.345)
    assert (act.limits.lower[0], act.limits.upper[0]) == (-12.0 * DEG, 10.0 * DEG)


def _edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


BASE = WPC86_FILE.read_text(encoding="utf-8")

# (what is wrong, (old text, new text) applied to wpc86.toml, field named in the error, words of the rule)
MALFORMED = [
    ("missing field", ("mass = 740.0e3", ""), "particulars.mass", "missing"),
    ("negative mass", ("mass = 740.0e3", "mass = -740.0e3"), "particulars.mass", "(0, inf)"),
    ("wrong unit sign: draft < 0", ("draft = 2.6 ", "draft = -2.6 "), "particulars.draft", "allowed range"),
    ("NaN", ("kg = 5.8", "kg = nan"), "particulars.kg", "finite"),
    ("wrong type", ("lwl = 85.66", 'lwl = "85.66 m"'), "particulars.lwl", "must be a number"),
    ("unknown key", ("kg = 5.8", "kg = 5.8\nkgg = 5.8"), "particulars.kgg", "unknown key"),
    ("KG above the depth", ("kg = 5.8", "kg = 5.8\ndepth = 5.0"), "particulars.kg", "allowed range"),
    ("LWL longer than LOA", ("lwl = 85.66", "lwl = 95.0"), "particulars.lwl", "allowed range"),
    ("LCG outside the waterline", ("lcg_from_transom = 39.0", "lcg_from_transom = 90.0"),
     "particulars.lcg_from_transom", "allowed range"),
    ("gyradius implausible", ("pitch_gyradius = 22.2716", "pitch_gyradius = 2.0"), "particulars.pitch_gyradius",
     "allowed range"),
    ("speed list unsorted", ("[0.0, 9.156, 11.581", "[0.0, 11.581, 9.156"), "speeds_ms", "not sorted"),
    ("duplicate speed", ("[0.0, 9.156, 11.581", "[0.0, 9.156, 9.156"), "speeds_ms", "duplicate"),
    ("negative speed", ("[0.0, 9.156", "[-1.0, 9.156"), "speeds_ms", "[0, 60]"),
    ("hull kind unknown", ('kind = "parametric"', 'kind = "wireframe"'), "hull.kind", "one of"),
    ("three hulls", ("hulls = 2 ", "hulls = 3 "), "hull.hulls", "(1, 2)"),
    ("mesh does not exist", ('kind = "parametric"', 'kind = "mesh"\nfile = "no-such-hull.stl"'), "hull.file",
     "does not exist"),
    ("mesh format unknown", ('kind = "parametric"', 'kind = "mesh"\nfile = "hull.xyz"'), "hull.file",
     "unknown mesh format"),
    ("hull spacing below the beam", ("hull_spacing = 21.0", "hull_spacing = 3.0"), "hull.hull_spacing",
     "allowed range"),
    ("actuator outside the hull", ("x = 32.0", "x = 60.0"), "tfoil.x", "between transom and bow"),
    ("T-foil above the waterline", ("z = -4.1", "z = 1.0"), "tfoil.z", "below the waterline"),
    ("flap ratio outside (0,1)", ("flap_chord_ratio = 0.25", "flap_chord_ratio = 1.0"), "tfoil.flap_chord_ratio",
     "(0, 1)"),
    ("angle limits reversed", ("fin_angle_deg = [-15.0, 15.0]", "fin_angle_deg = [15.0, -15.0]"),
     "tfoil.fin_angle_deg", "lower < upper"),
    ("rate <= 0", ("flap_rate_deg_s = 13.5", "flap_rate_deg_s = 0.0"), "tfoil.flap_rate_deg_s", "(0, 200]"),
    ("area inconsistent with the planform", ("area = 8.8 ", "area = 12.0 "), "tfoil.area", "span × mean chord"),
    ("count zero", ("count = 2                # one under", "count = 0  # one under"), "tfoil.count", ">= 1"),
    ("tab not at the transom", ("x = -39.0", "x = -10.0"), "trim_tab.x", "at the transom"),
    ("tab angle below zero", ("angle_deg = [0.0, 15.0]", "angle_deg = [-5.0, 15.0]"), "trim_tab.angle_deg",
     "within [0, 30]"),
    ("table missing", ("[trim_tab]", "[trim_tab_]"), "trim_tab", "missing"),
    ("name empty", ('name = "wpc86"', 'name = ""'), "name", "non-empty string"),
]


@pytest.mark.parametrize("old_new, field, rule", [m[1:] for m in MALFORMED], ids=[m[0] for m in MALFORMED])
def test_malformed_vessel_file_gives_one_error_naming_the_field(tmp_path: Path, old_new, field, rule):
    """Each kind of bad vessel file raises one DataFileError naming the file, the field and its rule."""
    path = tmp_path / "bad.toml"
    path.write_text(_edit(BASE, *old_new), encoding="utf-8")
    tomllib.loads(path.read_text(encoding="utf-8"))  # the edit keeps the file valid TOML
    with pytest.raises(DataFileError) as err:
        read_vessel_file(path)
    assert err.value.field == f"{path}:{field}"
    assert rule in err.value.message


def test_missing_and_invalid_toml_files_name_the_file(tmp_path: Path):
    """A missing file and a file that is not TOML both name the file."""
    with pytest.raises(DataFileError, match=re.escape(str(tmp_path / "none.toml"))):
        read_vessel_file(tmp_path / "none.toml")
    (tmp_path / "bad.toml").write_text("name = [", encoding="utf-8")
    with pytest.raises(DataFileError, match="not valid TOML"):
        read_vessel_file(tmp_path / "bad.toml")


def test_a_vessel_file_not_built_yet_names_the_build_command(tmp_path: Path):
    """load_vessel of a .toml whose NetCDF does not exist says to build it, with the exact command."""
    from ridecontrol.vessel.vessel import load_vessel

    path = tmp_path / "mine.toml"
    path.write_text(BASE, encoding="utf-8")
    with pytest.raises(InputError, match=re.escape(f"ridecontrol hydro build --vessel {path} --output "
                                                   f"{path.resolve().with_suffix('.nc')}")):
        load_vessel(path)


def test_s175_actuators_come_from_its_vessel_file():
    """The built-in s175 carries the T-foils and tabs of data/s175.toml (ours: four 10 m² foils, 5 m × 2 m tabs)."""
    from ridecontrol.vessel.vessel import load_vessel

    layout = load_vessel("s175").actuator_layout
    assert (layout.n_tfoils, layout.tfoil.area, layout.tab.span, layout.tab.chord) == (4, 10.0, 5.0, 2.0)
