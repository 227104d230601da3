"""The ``ridecontrol`` command-line tool: one module per subcommand, thin over the library (docs/guarantees.md).

The tool's interface is the command line (``ridecontrol --help``; entry point
:func:`ridecontrol.cli.main.main`), not Python names: the package exports none, so
importing it does not start numpy before :mod:`.main` has set the BLAS thread count.
"""

__all__: list[str] = []
