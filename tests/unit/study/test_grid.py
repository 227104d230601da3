"""Table-4 grid runner: parallel, resumable, Dask backend (issue 5 item 3)."""

import numpy as np
import pytest

from helpers.controllers import damper
from ridecontrol.study.grid import GridCase, GridSettings, run_grid
from ridecontrol.study.tables import grid_rows

CASES = (GridCase(4, 30.0), GridCase(5, 41.0))


@pytest.fixture(scope="module")
def controller_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("ctrl")
    files = {}
    for label, gain in (("pd", 1.0), ("mu", 2.0)):
        path = d / f"{label}.nc"
        damper(label, gain).save(path)
        files[label] = str(path)
    return files


def settings(hydro_file):
    return GridSettings(vessel=hydro_file, duration=60.0, dt=0.025, seed=1, start_time=5.0)


def test_grid_runs_resumes_and_tabulates(tmp_path, synthetic_hydro_file, controller_files):
    out = tmp_path / "study"
    grid = run_grid(CASES, lambda case: controller_files, settings(synthetic_hydro_file), out, n_jobs=2)
    assert list(grid["run"].values) == ["none", "pd", "mu"]
    assert list(grid["case"].values) == [c.case_id for c in CASES]
    assert float(grid["limit_violation"].max()) == 0.0
    # Resume: finished cases are not redone (their files keep their modification time) and give the same table.
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    again = run_grid(CASES, lambda case: controller_files, settings(synthetic_hydro_file), out)
    assert {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()} == stamps
    assert again.identical(grid)
    headers, rows = grid_rows(grid)
    assert len(rows) == 2 and rows[1][0] == 5


def test_interrupted_grid_only_runs_missing_cases(tmp_path, synthetic_hydro_file, controller_files, messages):
    out = tmp_path / "study"
    run_grid(CASES[:1], lambda case: controller_files, settings(synthetic_hydro_file), out, n_jobs=1)
    first = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    run_grid(CASES, lambda case: controller_files, settings(synthetic_hydro_file), out, n_jobs=1)
    # The finished case's entry is untouched and reported as reused; one new entry appears for the missing case.
    now = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    assert {k: now[k] for k in first} == first and len(now) == 2
    assert any("1 of 2 reused" in m for m in messages)


@pytest.mark.needs_distributed
def test_grid_on_a_dask_cluster_matches_local(tmp_path, synthetic_hydro_file, controller_files, distributed):
    # The same case through a Dask LocalCluster gives the same numbers to rounding: 1e-12 relative, since
    # the worker process may run BLAS with another thread count than this one (a last-bit difference).
    local = run_grid(CASES[:1], lambda c: controller_files, settings(synthetic_hydro_file), tmp_path / "a",
                     n_jobs=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1") as cl:
        remote = run_grid(CASES[:1], lambda c: controller_files, settings(synthetic_hydro_file), tmp_path / "b",
                          scheduler=cl.scheduler_address)
    for name in local.data_vars:
        np.testing.assert_allclose(local[name].values, remote[name].values, rtol=1e-12, atol=0)
