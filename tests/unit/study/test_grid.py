"""Table-4 grid runner: resumable, in one process (issue 5 item 3; the parallel and Dask runs are in
tests/integration/test_study_grid_processes.py)."""


from ridecontrol.study.grid import GridCase, GridSettings, run_grid

CASES = (GridCase(4, 30.0), GridCase(5, 41.0))


def settings(hydro_file):
    return GridSettings(vessel=hydro_file, duration=60.0, dt=0.025, seed=1, start_time=5.0)


def test_interrupted_grid_only_runs_missing_cases(tmp_path, synthetic_hydro_file, damper_files, messages):
    out = tmp_path / "study"
    run_grid(CASES[:1], lambda case: damper_files, settings(synthetic_hydro_file), out, n_jobs=1)
    first = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    run_grid(CASES, lambda case: damper_files, settings(synthetic_hydro_file), out, n_jobs=1)
    # The finished case's entry is untouched and reported as reused; one new entry appears for the missing case.
    now = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    assert {k: now[k] for k in first} == first and len(now) == 2
    assert any("1 of 2 reused" in m for m in messages)
