"""The one progress channel: library code logs, the CLI turns the log into lines and bars on stderr."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from click.testing import CliRunner

from ridecontrol.cli.console import NORMAL, QUIET, VERBOSE, MessageLines, ProgressBars, configure_logging, remove_handlers
from ridecontrol.cli.main import _register, cli, verbosity_of
from ridecontrol.errors import InputError
from ridecontrol.progress import ROOT_LOGGER, Progress, log_progress, progress_stride
from ridecontrol.simulation.discretisation import first_order_hold, propagate_linear
from ridecontrol.study.parallel import WorkUnit, run_units

_register()

TASK = "test task"
logger = logging.getLogger(f"{ROOT_LOGGER}.tests")


@pytest.fixture
def cli_logging():
    """Install the CLI's handlers for one test and take them off again (the logger is process-wide)."""
    installed = []

    def install(verbosity: str) -> logging.Logger:
        installed.append(configure_logging(verbosity))
        return installed[-1]

    yield install
    root = logging.getLogger(ROOT_LOGGER)
    remove_handlers(root)
    root.setLevel(logging.NOTSET)


def _square(x: int) -> int:
    return x * x


def test_progress_records_become_one_bar_per_task_and_messages_become_lines(cli_logging, capfd):
    # Two tasks draw two bars (their names and counts on stderr); an INFO message is a line; nothing on stdout.
    cli_logging(NORMAL)
    for done in range(0, 5):
        log_progress(logger, TASK, done, 4)
    log_progress(logger, "other task", 1, 2)
    logger.info("a message for the user")
    logger.debug("a detail")
    log_progress(logger, "other task", 2, 2)
    out, err = capfd.readouterr()
    assert out == ""
    assert "test task: 100%" in err and "4/4 [" in err and "other task: 100%" in err and "2/2 [" in err
    assert "a message for the user\n" in err and "a detail" not in err


def test_a_finished_task_closes_its_bar(cli_logging):
    # The bar of a task is closed (and forgotten) once done reaches total.
    root = cli_logging(NORMAL)
    bars = next(h for h in root.handlers if isinstance(h, ProgressBars))
    log_progress(logger, TASK, 1, 3)
    assert list(bars._bars) == [TASK]
    log_progress(logger, TASK, 3, 3)
    assert bars._bars == {}


def test_verbose_prints_debug_lines_and_quiet_only_warnings(cli_logging, capfd):
    # -v: DEBUG messages appear; -q: INFO and progress are silent, warnings still shown.
    cli_logging(VERBOSE)
    logger.debug("a detail")
    assert "a detail" in capfd.readouterr().err
    root = cli_logging(QUIET)
    assert not any(isinstance(h, ProgressBars) for h in root.handlers)
    assert [type(h) for h in root.handlers if isinstance(h, (MessageLines, ProgressBars))] == [MessageLines]
    logger.info("progress news")
    log_progress(logger, TASK, 1, 2)
    logger.warning("careful")
    err = capfd.readouterr().err
    assert "progress news" not in err and TASK not in err and "careful" in err


def test_the_cli_group_sets_the_level_from_v_and_q(cli_logging):
    # The global options reach the logger; both together are refused with exit status 2.
    runner = CliRunner()
    for args, level in ((["-q"], logging.WARNING), (["-v"], logging.DEBUG), ([], logging.INFO)):
        assert runner.invoke(cli, [*args, "hydro", "--help"]).exit_code == 0
        lines = [h for h in logging.getLogger(ROOT_LOGGER).handlers if isinstance(h, MessageLines)]
        assert [h.level for h in lines] == [level]
    both = runner.invoke(cli, ["-v", "-q", "hydro", "--help"])
    assert both.exit_code == 2 and "not both" in both.output
    with pytest.raises(InputError):
        verbosity_of(True, True)


def test_library_calls_print_nothing_without_logging_configured(capfd):
    # A library loop that logs progress and a study runner print nothing when nobody configured logging.
    remove_handlers(logging.getLogger(ROOT_LOGGER))
    hold = first_order_hold(np.array([[-1.0]]), np.array([[1.0]]), 0.1)
    propagate_linear(hold, np.ones((50, 1)), np.zeros(1))
    results = {}
    failures = run_units([WorkUnit(str(i), _square, i) for i in range(3)], results.__setitem__)
    log_progress(logger, TASK, 1, 2)
    assert failures == [] and results == {"0": 0, "1": 1, "2": 4}
    assert capfd.readouterr() == ("", "")


def test_run_units_logs_its_progress_and_failures(caplog):
    # One progress record per stored unit (plus the start), one ERROR record naming a failed unit.
    caplog.set_level(logging.DEBUG, logger=ROOT_LOGGER)
    units = [WorkUnit("a", _square, 2), WorkUnit("b", _square, "x")]
    failures = run_units(units, lambda label, result: None, total=3, unit_name="sample")
    progress = [r.progress for r in caplog.records if isinstance(getattr(r, "progress", None), Progress)]
    assert progress == [Progress("samples", 1, 3), Progress("samples", 2, 3)]
    errors = [r.getMessage() for r in caplog.records if r.levelno == logging.ERROR]
    assert failures[0][0] == "b" and errors == [f"sample b failed: {failures[0][1]}"]


@pytest.mark.parametrize("total,stride", [(1, 1), (100, 1), (101, 2), (36000, 360)])
def test_progress_stride_keeps_a_task_near_a_hundred_records(total, stride):
    # Every stride-th step of a total-step loop is reported: at most ~100 records per task.
    assert progress_stride(total) == stride
    assert -(-total // stride) <= 100
