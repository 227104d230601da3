"""Every public function, class and method is documented the numpydoc way.

As python-control's ``docstrings_test.py`` does, each public callable is run through
``numpydoc.validate``: it must have a docstring (GL08), document every parameter of
its signature (PR01) and no parameter it does not have (PR02). Modules must have a
docstring. The test is parametrised by subpackage, so ``-k robust`` checks one.

The public namespace is checked too (docs/architecture.md, "Public namespaces"):
every name of each subpackage's ``__all__`` (and of the top ``__all__``) exists, is
listed in the package's catalogue docstring, is documented the numpydoc way if it is
a function or class, and each such object is exported by exactly one subpackage (the
top package's re-exports being the one allowed second path).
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


def namespaces() -> list[str]:
    """Every subpackage of ridecontrol, nested ones (``robust.mu``) included: the public namespaces."""
    found = ["ridecontrol"]
    for top in subpackages():
        found += [m for m in modules_of(top) if hasattr(importlib.import_module(m), "__path__")]
    return found


def namespace_errors(package_name: str, numpydoc_validate) -> list[str]:
    """Problems of one package's ``__all__``: a missing name, one not in the catalogue, an undocumented one."""
    package = importlib.import_module(package_name)
    if not hasattr(package, "__all__"):
        return [f"{package_name}: no __all__"]
    catalogue, errors = package.__doc__ or "", []
    for name in package.__all__:
        if not hasattr(package, name):
            errors.append(f"{package_name}.{name}: in __all__ but not defined")
            continue
        if name not in catalogue:
            errors.append(f"{package_name}.{name}: not listed in the package's catalogue docstring")
        obj = getattr(package, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            result = numpydoc_validate.validate(f"{obj.__module__}.{obj.__qualname__}")
            errors += [f"{package_name}.{name}: {code} {message}" for code, message in result["errors"]
                       if code in CHECKED_CODES]
    return errors


def exporters_of_each_object() -> dict[int, list[str]]:
    """``id`` of every object a subpackage exports (not plain numbers or strings) -> ``package.name`` of each export."""
    exporters: dict[int, list[str]] = {}
    for package_name in namespaces()[1:]:  # the top package re-exports by design
        package = importlib.import_module(package_name)
        for name in getattr(package, "__all__", ()):
            obj = getattr(package, name, None)
            if not isinstance(obj, (int, float, str, bytes, type(None))):
                exporters.setdefault(id(obj), []).append(f"{package_name}.{name}")
    return exporters


@pytest.mark.parametrize("package_name", namespaces())
def test_namespace_is_complete_catalogued_and_documented(package_name: str, numpydoc_validate) -> None:
    errors = namespace_errors(package_name, numpydoc_validate)
    assert not errors, f"{len(errors)} problems in the namespace {package_name}:\n" + "\n".join(errors)


def test_each_public_object_has_one_import_path() -> None:
    shared = [where for where in exporters_of_each_object().values() if len(where) > 1]
    assert not shared, f"objects exported by more than one subpackage: {shared}"


def test_top_level_names_come_from_the_subpackage_namespaces() -> None:
    # ridecontrol.<name> is the same object as ridecontrol.<subpackage>.<name>, the canonical path.
    exported = exporters_of_each_object()
    stray = [name for name in ridecontrol.__all__ if name != "__version__" and id(getattr(ridecontrol, name)) not in exported]
    assert not stray, f"top-level names no subpackage exports: {stray}"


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


def test_namespace_checker_catches_planted_faults(tmp_path, monkeypatch, numpydoc_validate) -> None:
    # A name in __all__ that is not defined, one missing from the catalogue, one with an undocumented parameter.
    (tmp_path / "rc_namespace_probe").mkdir()
    (tmp_path / "rc_namespace_probe" / "__init__.py").write_text(
        '"""Probe.\n\nf\n    Add.\n"""\n\n__all__ = ["f", "g", "h"]\n\n\ndef f(a):\n    """Add.\n    """\n\n\n'
        'def h():\n    """Nothing.\n    """\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    errors = namespace_errors("rc_namespace_probe", numpydoc_validate)
    assert [e.split(":")[0] for e in errors] == ["rc_namespace_probe.f", "rc_namespace_probe.g",
                                                 "rc_namespace_probe.h"], errors
    assert "PR01" in errors[0] and "not defined" in errors[1] and "catalogue" in errors[2]


@pytest.mark.parametrize("top", subpackages())
def test_every_public_module_declares_its_all(top: str) -> None:
    # Underscored modules (robust.mu's layout) are private; every other module says what it offers.
    missing, undefined = [], []
    for name in modules_of(top):
        if name.rsplit(".", 1)[-1].startswith("_"):
            continue
        module = importlib.import_module(name)
        if not hasattr(module, "__all__"):
            missing.append(name)
        undefined += [f"{name}.{n}" for n in getattr(module, "__all__", ()) if not hasattr(module, n)]
    assert not missing and not undefined, f"no __all__: {missing}; in __all__ but undefined: {undefined}"
