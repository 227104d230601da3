"""Table-4 grid runner across processes: two loky workers, and a Dask LocalCluster (issue 5 item 3).

Moved from tests/unit/study/test_grid.py (process pools and a Dask cluster are integration).
"""

import numpy as np
import pytest

from ridecontrol.study.grid import GridCase, GridSettings, run_grid
from ridecontrol.study.tables import grid_rows

CASES = (GridCase(4, 30.0), GridCase(5, 41.0))


def settings(hydro_file):
    return GridSettings(vessel=hydro_file, duration=60.0, dt=0.025, seed=1, start_time=5.0)


def test_grid_runs_resumes_and_tabulates(tmp_path, synthetic_hydro_file, damper_files):
    out = tmp_path / "study"
    grid = run_grid(CASES, lambda case: damper_files, settings(synthetic_hydro_file), out, n_jobs=2)
    assert list(grid["run"].values) == ["none", "pd", "mu"]
    assert list(grid["case"].values) == [c.case_id for c in CASES]
    assert float(grid["limit_violation"].max()) == 0.0
    # Resume: finished cases are not redone (their files keep their modification time) and give the same table.
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    again = run_grid(CASES, lambda case: damper_files, settings(synthetic_hydro_file), out)
    assert {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()} == stamps
    assert again.identical(grid)
    headers, rows = grid_rows(grid)
    assert len(rows) == 2 and rows[1][0] == 5


@pytest.mark.needs_distributed
def test_grid_on_a_dask_cluster_matches_local(tmp_path, synthetic_hydro_file, damper_files, distributed):
    # The same case through a Dask LocalCluster gives the same numbers to rounding: 1e-12 relative, since
    # the worker process may run BLAS with another thread count than this one (a last-bit difference).
    local = run_grid(CASES[:1], lambda c: damper_files, settings(synthetic_hydro_file), tmp_path / "a",
                     n_jobs=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1") as cl:
        remote = run_grid(CASES[:1], lambda c: damper_files, settings(synthetic_hydro_file), tmp_path / "b",
                          scheduler=cl.scheduler_address)
    for name in local.data_vars:
        np.testing.assert_allclose(local[name].values, remote[name].values, rtol=1e-12, atol=0)
