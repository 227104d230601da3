"""Sanity checks of the shipped wpc86 hydrodynamic data (src/ridecontrol/data/wpc86.nc)."""

from __future__ import annotations

import numpy as np
import pytest

from ridecontrol.hydro.analysis import (
    uncoupled_natural_frequencies,
    response_amplitude_operators,
    wave_slope_normalised_pitch,
)
from ridecontrol.hydro.dataset import load_hydro_dataset, wpc86_data_path
from ridecontrol.model.particulars import WPC86, WPC86_ACTUATORS, WPC86_SPEEDS_MS

DATA = wpc86_data_path()


@pytest.fixture(scope="module")
def ds():
    return load_hydro_dataset(DATA)


def test_file_is_small_and_holds_the_paper_speeds(ds):
    """The shipped file is < 2 MB and holds U = 0 and the five full-scale paper speeds (exact)."""
    assert DATA.stat().st_size < 2_000_000
    assert np.allclose(ds["forward_speed"].values, WPC86_SPEEDS_MS)
    assert ds.attrs["tfoil_x"] == WPC86_ACTUATORS.tfoil_x and ds.attrs["tab_x"] == WPC86_ACTUATORS.tab_x


def test_mass_and_inertia(ds):
    """M = ρ∇ of the mesh within 0.5 % of 740 t, I55 = M_published·(0.26 L)² (rel. 1e-9)."""
    m = ds["inertia_matrix"].values
    assert m[0, 0] == pytest.approx(WPC86.mass, rel=5e-3)
    assert m[1, 1] == pytest.approx(WPC86.pitch_inertia, rel=1e-9)


def test_diagonal_damping_non_negative_everywhere(ds):
    """Radiation damping B33, B55 ≥ 0 at every speed and frequency (no energy input by radiation)."""
    b = ds["radiation_damping"].values
    assert np.all(b[..., 0, 0] >= 0.0) and np.all(b[..., 1, 1] >= 0.0)


@pytest.mark.parametrize("speed", WPC86_SPEEDS_MS)
def test_heave_follows_long_waves(ds, speed):
    """Long-wave limit: the ship contours the wave, |X3|/a → 1 at the lowest ω (0.15 rad/s, λ ≈ 2.7 km),
    within 2 %, at every speed."""
    raos = response_amplitude_operators(ds, speed)
    assert abs(raos[0, 0]) == pytest.approx(1.0, abs=0.02)


def test_pitch_follows_wave_slope_at_zero_speed(ds):
    """Long-wave limit at U = 0: |X5|/(k a) → 1 at the lowest ω within 2 %."""
    raos = response_amplitude_operators(ds, 0.0)
    assert wave_slope_normalised_pitch(ds, raos)[0] == pytest.approx(1.0, abs=0.02)


@pytest.mark.xfail(strict=True, reason="STF speed terms (A55 += U²/ω_e² A33⁰ etc.) are not valid for "
                   "ω_e L/U ≲ 1; at 41 kn the long-wave pitch RAO/(ka) is far below 1 (docs/hydrodynamics.md)")
def test_pitch_follows_wave_slope_at_design_speed(ds):
    """Physical long-wave limit |X5|/(k a) → 1 at 21.093 m/s, within 10 %: a known failure of STF here."""
    raos = response_amplitude_operators(ds, WPC86_SPEEDS_MS[-1])
    assert wave_slope_normalised_pitch(ds, raos)[0] == pytest.approx(1.0, abs=0.1)


@pytest.mark.parametrize("speed", WPC86_SPEEDS_MS)
def test_natural_periods_plausible(ds, speed):
    """Uncoupled natural periods 2π/ω_n with ω_n² (M + A(ω_n)) = C: between 2.5 and 8 s. The simple
    estimate T3 = 2π√((1 + a)∇/(g A_wp)) with ∇/A_wp = 1.4 m and a ≈ 0.5 gives 2.9 s for these particulars."""
    wn = uncoupled_natural_frequencies(ds, speed)
    for dof in ("Heave", "Pitch"):
        assert 2.5 < 2 * np.pi / wn[dof] < 8.0


def test_attributes_carry_particulars_and_actuators(ds):
    """The vessel model reads lwl, lcg_from_transom and the actuator layout from the global attributes."""
    assert ds.attrs["lwl"] == WPC86.lwl and ds.attrs["lcg_from_transom"] == WPC86.lcg_from_transom
    assert ds.attrs["name"] == "wpc86" and ds.attrs["n_tfoils"] == 2 and ds.attrs["tab_z"] == WPC86_ACTUATORS.tab_z


def test_cli_check_reports_valid_file_and_rejects_missing_one(tmp_path):
    """`ridecontrol hydro check` prints 'valid' and the speed table for the shipped file (exit 0); a missing
    file raises DataFileError naming the path (the main CLI turns it into one line and exit 2)."""
    from click.testing import CliRunner

    from ridecontrol.cli.hydro import hydro
    from ridecontrol.errors import DataFileError

    runner = CliRunner()
    ok = runner.invoke(hydro, ["check", str(DATA)])
    assert ok.exit_code == 0 and "valid" in ok.output and "| 21.093 |" in ok.output
    missing = runner.invoke(hydro, ["check", str(tmp_path / "none.nc")])
    assert isinstance(missing.exception, DataFileError) and "none.nc" in str(missing.exception)


@pytest.mark.parametrize("speed", WPC86_SPEEDS_MS)
def test_pitch_near_wave_slope_in_moderately_long_waves(ds, speed):
    """For 4 ≤ λ/L ≤ 6.5 (ω ≈ 0.39-0.49 rad/s) the ship still nearly follows the wave slope:
    0.9 < |X5|/(ka) < 1.25 at every speed (the upper margin allows the approach to the pitch resonance)."""
    w = ds["omega"].values
    wavelength_ratio = 2 * np.pi * 9.81 / w**2 / WPC86.lwl
    band = (wavelength_ratio >= 4.0) & (wavelength_ratio <= 6.5)
    assert band.sum() >= 2
    ratio = wave_slope_normalised_pitch(ds, response_amplitude_operators(ds, speed))[band]
    assert np.all((ratio > 0.9) & (ratio < 1.25)), ratio
