"""Support code of the tests that is not a fixture (fixtures live in tests/conftest.py).

Imported as the plain package ``helpers`` (``tests`` is on ``sys.path`` through
``pythonpath`` in pyproject.toml); no test module imports another test module.
"""
