"""The public API of ``import ridecontrol as rc``: lazy, complete, and one path per object.

``import ridecontrol`` must not load numpy (the CLI sets the BLAS thread count before
numpy starts; docs/architecture.md), so the entry points are loaded on first use
(PEP 562). Every name of ``ridecontrol.__all__`` must resolve, and to the very object
its subpackage exports (the one allowed second path, docs/python-api.md).
"""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

import ridecontrol


def test_import_ridecontrol_leaves_numpy_unloaded() -> None:
    # A fresh interpreter: this one has numpy loaded by conftest already.
    code = "import sys, ridecontrol; print('numpy' in sys.modules, 'ridecontrol.vessel' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]


@pytest.mark.parametrize("name", ridecontrol.__all__)
def test_every_top_level_name_resolves_to_its_subpackage_object(name: str) -> None:
    obj = getattr(ridecontrol, name)
    if name == "__version__":
        assert isinstance(obj, str) and obj
        return
    home = importlib.import_module(ridecontrol._ENTRY_POINTS[name])
    assert name in home.__all__, f"{home.__name__} does not export {name}"
    assert obj is getattr(home, name)


def test_dir_lists_the_lazy_names_and_unknown_names_raise() -> None:
    assert set(ridecontrol.__all__) <= set(dir(ridecontrol))
    with pytest.raises(AttributeError, match="no attribute 'not_a_name'"):
        ridecontrol.not_a_name  # noqa: B018  (the attribute access is the test)
