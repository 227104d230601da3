"""Where the external programs of the tests are: the headless browser and the linters."""

import shutil
import sys
from pathlib import Path


def chromium_binary() -> str | None:
    """The headless browser of the report tests (Debian's ``chromium``), or None.

    Returns
    -------
    str or None
        The path of the program, when installed.
    """
    return next(filter(None, (shutil.which(name) for name in ("chromium", "chromium-browser"))), None)


def tool_binary(name: str) -> str | None:
    """A command-line tool of the ``test`` extra: next to this interpreter first (the venv), then on PATH.

    Parameters
    ----------
    name : str
        The program, e.g. ``"ruff"``.

    Returns
    -------
    str or None
        The path of the program, when installed.
    """
    beside = Path(sys.executable).parent / name
    return str(beside) if beside.exists() else shutil.which(name)
