"""Every public function, class and method is documented the numpydoc way.

As python-control's ``docstrings_test.py`` does, each public callable is run through
``numpydoc.validate``: it must have a docstring (GL08), document every parameter of
its signature (PR01) and no parameter it does not have (PR02). Modules must have a
docstring. The test is parametrised by subpackage, so ``-k robust`` checks one.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from pathlib import Path

import pytest

import ridecontrol

pytestmark = pytest.mark.needs_numpydoc

PACKAGE = Path(ridecontrol.__file__).resolve().parent
CHECKED_CODES = {"GL08", "PR01", "PR02"}


def subpackages() -> list[str]:
    """Top-level subpackages and modules of ridecontrol, the test's parameters."""
    return sorted(info.name for info in pkgutil.iter_modules([str(PACKAGE)]) if info.name != "__main__")


def modules_of(top: str) -> list[str]:
    """Dotted names of ``ridecontrol.<top>`` and every module below it."""
    path = PACKAGE / top
    if not path.is_dir():
        return [f"ridecontrol.{top}"]
    # the prefix lets walk_packages import a subpackage (robust.mu) to walk into it
    names = [f"ridecontrol.{top}"]
    names += [info.name for info in pkgutil.walk_packages([str(path)], prefix=f"ridecontrol.{top}.")]
    return names


def own_public_objects(module) -> list[tuple[str, object]]:
    """Public functions and classes defined in ``module`` (not imported into it), with public methods."""
    found = []
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(obj):
            found.append((f"{module.__name__}.{name}", obj))
        elif inspect.isclass(obj):
            found.append((f"{module.__name__}.{name}", obj))
            for meth_name, meth in vars(obj).items():
                if meth_name.startswith("_") or not inspect.isfunction(meth):
                    continue
                found.append((f"{module.__name__}.{name}.{meth_name}", meth))
    return found


def docstring_errors(module_name: str, numpydoc_validate) -> list[str]:
    """numpydoc errors of the checked codes for every public object of one module (``numpydoc.validate`` given)."""
    module = importlib.import_module(module_name)
    errors = []
    if not (module.__doc__ or "").strip():
        errors.append(f"{module_name}: GL08 module has no docstring")
    for qualname, _obj in own_public_objects(module):
        result = numpydoc_validate.validate(qualname)
        errors += [f"{qualname}: {code} {message}" for code, message in result["errors"] if code in CHECKED_CODES]
    return errors


@pytest.mark.parametrize("top", subpackages())
def test_public_api_is_documented_numpydoc_way(top: str, numpydoc_validate) -> None:
    errors = [e for name in modules_of(top) for e in docstring_errors(name, numpydoc_validate)]
    assert not errors, f"{len(errors)} docstring problems in ridecontrol.{top}:\n" + "\n".join(errors)


def test_every_module_file_is_imported_by_the_check() -> None:
    # A module pkgutil cannot see (e.g. a folder without __init__.py) would escape the check.
    files = {".".join(p.relative_to(PACKAGE).with_suffix("").parts).removesuffix("__init__").rstrip(".")
             for p in PACKAGE.rglob("*.py") if p.name != "__main__.py"}
    seen = {m.removeprefix("ridecontrol.") for top in subpackages() for m in modules_of(top)}
    # "" is the top-level __init__.py, checked by the docstring test of each subpackage's import.
    assert files - {""} <= seen, sorted(files - seen - {""})


def test_checker_catches_an_undocumented_parameter(tmp_path, monkeypatch, numpydoc_validate) -> None:
    # The check must be able to fail: a function whose parameter is not documented is caught.
    (tmp_path / "rc_docstring_probe.py").write_text(
        '"""Probe."""\n\ndef f(a, b):\n    """Add.\n\n    Parameters\n    ----------\n    a : int\n        One.\n    """\n    return a + b\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    errors = docstring_errors("rc_docstring_probe", numpydoc_validate)
    assert any("PR01" in e and "b" in e for e in errors), errors
