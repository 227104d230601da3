"""Output sets: a run's files appear together or not at all."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from ridecontrol.errors import InputError
from ridecontrol.io import STAGING_PREFIX, output_set, remove_stale_staging, write_text


def test_output_set_moves_every_file_on_success(tmp_path):
    out = tmp_path / "run"
    with output_set(out) as outputs:
        write_text("a", outputs.path(out / "a.csv"))
        write_text("b", outputs.path(out / "sub" / "b.md"))
        assert not out.exists()  # nothing visible before the run ends
    assert (out / "a.csv").read_text() == "a" and (out / "sub" / "b.md").read_text() == "b"
    assert not list(tmp_path.glob(f"{STAGING_PREFIX}*"))


def test_output_set_leaves_nothing_when_the_run_fails(tmp_path):
    (tmp_path / "old.csv").write_text("old")
    with pytest.raises(KeyboardInterrupt):
        with output_set(tmp_path) as outputs:
            write_text("new", outputs.path(tmp_path / "old.csv"))
            write_text("x", outputs.path(tmp_path / "x.csv"))
            raise KeyboardInterrupt
    assert (tmp_path / "old.csv").read_text() == "old"  # existing file undamaged
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.csv"]


def test_output_set_checks_targets_before_the_work(tmp_path):
    (tmp_path / "taken").mkdir()
    with pytest.raises(InputError, match="is a folder"):
        with output_set(tmp_path, planned=[tmp_path / "taken"]):
            pytest.fail("the block must not run")
    with pytest.raises(InputError, match="outside the output folder"):
        with output_set(tmp_path / "a") as outputs:
            outputs.path(tmp_path / "b.csv")


def test_stale_staging_of_a_dead_process_is_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f"{STAGING_PREFIX}{int(dead.stdout)}-abc"
    stale.mkdir()
    (stale / "big.nc.tmp").write_text("partial")
    live = tmp_path / f"{STAGING_PREFIX}{os.getpid()}-def"
    live.mkdir()
    assert remove_stale_staging(tmp_path) == [stale]
    assert live.exists() and not stale.exists()
