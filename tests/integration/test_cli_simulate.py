"""``ridecontrol simulate``: outputs and bad-input handling (issue 2)."""

import subprocess
import sys

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from helpers.controllers import damper
from ridecontrol.cli.main import _register, cli
from ridecontrol.io import write_netcdf

_register()


def invoke(args):
    return CliRunner().invoke(cli, args, catch_exceptions=False)


def test_simulate_writes_labelled_outputs(tmp_path, synthetic_hydro_file):
    out = tmp_path / "run.nc"
    res = invoke(["simulate", "--vessel", synthetic_hydro_file, "--sea-state", "5", "--speed-kn", "30",
                  "--duration", "200", "--dt", "0.05", "--seed", "1", "--output", str(out), "--no-progress"])
    assert res.exit_code == 0, res.output
    assert "heave" in res.output and "MSI bow" in res.output
    ds = xr.open_dataset(out)
    for name, units in [("wave_elevation", "m"), ("heave", "m"), ("pitch", "rad"), ("heave_velocity", "m/s"),
                        ("pitch_velocity", "rad/s"), ("heave_acceleration", "m/s^2"),
                        ("pitch_acceleration", "rad/s^2")]:
        assert ds[name].attrs["units"] == units
    assert ds["time"].attrs["units"] == "s"
    assert ds.attrs["hs"] == 3.25 and ds.attrs["tp"] == 9.7 and ds.attrs["seed"] == 1
    assert ds.attrs["spectrum"] == "ittc"
    for suffix in ("_motions.png", "_rao.png", "_metrics.csv", "_metrics.md"):
        assert (tmp_path / f"run{suffix}").exists()


def test_model_scale_reports_model_units(tmp_path, synthetic_hydro_file):
    # Froude scaling λ = 22: model speed 4.497 m/s is 21.09 m/s full scale; times ÷√22, heave ÷22, pitch unchanged.
    full, model = tmp_path / "full.nc", tmp_path / "model.nc"
    base = ["simulate", "--vessel", synthetic_hydro_file, "--sea-state", "5", "--seed", "3", "--no-progress"]
    assert invoke(base + ["--speed", "21.093", "--duration", "300", "--dt", "0.05", "--output", str(full)]).exit_code == 0
    res = invoke(base + ["--model-scale", "22", "--speed", str(21.093 / 22**0.5), "--duration", str(300 / 22**0.5),
                         "--dt", str(0.05 / 22**0.5), "--output", str(model)])
    assert res.exit_code == 0, res.output
    f, m = xr.open_dataset(full), xr.open_dataset(model)
    assert m.attrs["model_scale"] == 22.0
    np.testing.assert_allclose(m["time"].values, f["time"].values / 22**0.5, rtol=1e-12)
    np.testing.assert_allclose(m["heave"].values, f["heave"].values / 22, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(m["pitch"].values, f["pitch"].values, rtol=1e-9, atol=1e-12)
    assert m.attrs["speed"] == pytest.approx(4.497, rel=1e-3)


def nan_file(tmp_path, synthetic_hydro):
    bad = synthetic_hydro.copy(deep=True)
    bad["added_mass"][0, 3, 0, 0] = np.nan
    path = tmp_path / "nan.nc"
    write_netcdf(bad, path)
    return str(path)


@pytest.mark.parametrize("args,field", [
    (["--hs", "-1", "--tp", "9"], "hs"),
    (["--sea-state", "12"], "sea_state"),
    (["--speed-kn", "60"], "speed_kn"),
    (["--vessel", "/nonexistent/vessel.nc"], "vessel.nc"),
    ("NAN", "added_mass"),
])
def test_bad_input_one_line_nonzero_exit_no_output(tmp_path, synthetic_hydro_file, synthetic_hydro, args, field):
    out = tmp_path / "run.nc"
    if args == "NAN":
        args = ["--vessel", nan_file(tmp_path, synthetic_hydro)]
    elif "--vessel" not in args:
        args = ["--vessel", synthetic_hydro_file] + args
    res = invoke(["simulate", *args, "--duration", "100", "--output", str(out), "--no-progress"])
    assert res.exit_code != 0
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and field in lines[0], res.output
    assert not any(p.name.startswith("run") for p in tmp_path.iterdir())


@pytest.mark.smoke  # a `ridecontrol simulate` subprocess through the real entry point
def test_console_entry_point_exit_code(tmp_path):
    # The real entry point (python -m ridecontrol) exits 2 with one line on stderr.
    proc = subprocess.run([sys.executable, "-m", "ridecontrol", "simulate", "--sea-state", "9",
                           "--output", str(tmp_path / "x.nc")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "sea_state" in proc.stderr
    assert not (tmp_path / "x.nc").exists()


def test_same_seed_gives_identical_netcdf(tmp_path, synthetic_hydro_file):
    # Issue 5: the same seed gives identical results, closed loop included (byte-identical NetCDF files).
    damper("damper").save(tmp_path / "pd.nc")
    outs = []
    for i in range(2):
        out = tmp_path / f"r{i}.nc"
        res = invoke(["simulate", "--vessel", synthetic_hydro_file, "--speed-kn", "41", "--duration", "100",
                      "--seed", "7", "--controller-file", str(tmp_path / "pd.nc"), "--sensor-noise", "0.01", "0.05",
                      "--output", str(out), "--no-progress"])
        assert res.exit_code == 0, res.output
        outs.append(out)
    assert xr.open_dataset(outs[0]).identical(xr.open_dataset(outs[1]))
    assert outs[0].read_bytes() == outs[1].read_bytes()
