"""ruff finds nothing in src, tests, benchmarks and scripts (the rules of [tool.ruff] in pyproject.toml).

The rules are pyflakes' (F): an unused import or variable, an undefined name, a star
import, an f-string without fields. The check is exact: any finding fails the test,
which prints ruff's own report.
"""

import subprocess

import pytest

from helpers.paths import REPO_ROOT
from helpers.tools import tool_binary

CHECKED = ("src", "tests", "benchmarks", "scripts")


@pytest.mark.needs_ruff
def test_ruff_finds_nothing():
    result = subprocess.run([tool_binary("ruff"), "check", "--no-cache", *CHECKED], cwd=REPO_ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
