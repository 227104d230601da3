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


def test_discarded_file_of_an_earlier_set_is_removed_on_commit(tmp_path):
    """A file of an earlier, larger set that this run does not write is removed when the new set moves in."""
    (tmp_path / "run_actuators.png").write_text("closed-loop run")
    (tmp_path / "run.nc").write_text("closed-loop run")
    with output_set(tmp_path) as outputs:
        write_text("open-loop run", outputs.path(tmp_path / "run.nc"))
        outputs.discard(tmp_path / "run_actuators.png")
        assert (tmp_path / "run_actuators.png").exists()  # only on commit
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]
    assert (tmp_path / "run.nc").read_text() == "open-loop run"


def test_interrupt_during_the_moves_is_held_until_the_set_is_complete(tmp_path, monkeypatch):
    """SIGINT arriving while the files move is delivered only after the last move: the set is complete,
    also when another thread exists (the kernel may then deliver the signal to that thread)."""
    import signal
    import threading

    import ridecontrol.io as io

    real_replace, sent = os.replace, []

    def replace_and_interrupt(src, dst):
        if not sent and STAGING_PREFIX in str(src) and os.path.dirname(dst) == str(tmp_path):  # a final move
            sent.append(dst)
            os.kill(os.getpid(), signal.SIGINT)
        real_replace(src, dst)

    monkeypatch.setattr(io.os, "replace", replace_and_interrupt)
    # Python's own SIGINT handler, whatever an earlier test (a CLI run, a Dask cluster) left installed.
    previous_handler = signal.signal(signal.SIGINT, signal.default_int_handler)
    stop = threading.Event()
    other = threading.Thread(target=stop.wait, daemon=True)
    other.start()
    with pytest.raises(KeyboardInterrupt):
        with output_set(tmp_path) as outputs:
            for name in ("a.csv", "b.csv", "c.csv"):
                write_text(name, outputs.path(tmp_path / name))
    stop.set()
    signal.signal(signal.SIGINT, previous_handler)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.csv", "c.csv"]


def test_errors_name_the_callers_option(tmp_path):
    """output_set(field=...) names the user's option (e.g. outdir) in its errors."""
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError) as err:
        with output_set(tmp_path / "file" / "sub", field="outdir"):
            pytest.fail("the block must not run")
    assert err.value.field == "outdir"
