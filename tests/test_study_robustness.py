"""Robustness Monte Carlo over the ±20 % coefficient box (issue 5 item 4)."""

import control
import numpy as np
import pytest

from ridecontrol.allocation.exact import ExactAllocator
from ridecontrol.controller import LinearController
from ridecontrol.simulation.scenario import Scenario
from ridecontrol.study.evaluation import AllocatorChoice
from ridecontrol.study.robustness import RobustnessSettings, monte_carlo, spread_rows
from ridecontrol.waves import nato_sea_state
from study_support import unstable


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    s = control.tf("s")
    d = tmp_path_factory.mktemp("ctrl")
    k = control.append(control.tf(-1e5 * s / (0.05 * s + 1)), control.tf(-1e7 * s / (0.05 * s + 1)))
    LinearController(control.ss(k), "damper", "pd").save(d / "pd.nc")
    return {"pd": str(d / "pd.nc")}


def test_monte_carlo_is_seeded_and_reports_reductions(synthetic_hydro_file, files):
    settings = RobustnessSettings(vessel=synthetic_hydro_file,
                                  scenario=Scenario(nato_sea_state(5), 21.09, duration=60.0, seed=2, dt=0.025),
                                  uncertainty=0.2, allocator=AllocatorChoice(ExactAllocator), start_time=5.0)
    a = monte_carlo(files, settings, n_samples=3, seed=4, extra_points={"corner": np.ones(8)}, n_jobs=1)
    b = monte_carlo(files, settings, n_samples=3, seed=4, n_jobs=1)
    # Samples lie in the box and are reproducible from the seed.
    assert float(np.abs(a["delta"].sel(sample=["mc000", "mc001", "mc002"])).max()) <= 1.0
    np.testing.assert_array_equal(a["delta"].values[:3], b["delta"].values)
    np.testing.assert_array_equal(a["rms_pitch"].values[:3], b["rms_pitch"].values)
    # A pure damper keeps every sample stable and reduces pitch against the same vessel uncontrolled.
    assert bool(a["stable"].all())
    assert float(a["pitch_reduction"].sel(run="pd").min()) > 0.0
    np.testing.assert_allclose(a["pitch_reduction"].sel(run="none"), 0.0)
    headers, rows = spread_rows(a)
    assert rows[1][1] == "pitch" and rows[1][2] == "3/3" and "corner %" in headers


def test_a_controller_unstable_in_every_sample_gets_a_row_saying_so(synthetic_hydro_file, tmp_path):
    # Unstable in every sample: the row reports 0 of N stable and no statistics instead of failing.
    unstable("never").save(tmp_path / "never.nc")
    settings = RobustnessSettings(vessel=synthetic_hydro_file,
                                  scenario=Scenario(nato_sea_state(5), 21.09, duration=30.0, seed=2, dt=0.025),
                                  uncertainty=0.2, allocator=AllocatorChoice(ExactAllocator), start_time=5.0)
    mc = monte_carlo({"never": str(tmp_path / "never.nc")}, settings, n_samples=2, seed=1, n_jobs=1,
                     extra_points={"nominal": np.zeros(8)})
    assert not bool(mc["stable"].sel(run="never").any())
    headers, rows = spread_rows(mc, mc.sel(sample="nominal"))
    assert [row[:3] for row in rows] == [["never", name, "0/2"] for name in ("heave", "pitch", "bow MSI")]
    stats = slice(headers.index("min %"), headers.index("min / nominal") + 1)
    assert all(np.isnan(value) for row in rows for value in row[stats])
