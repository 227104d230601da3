"""The ``ridecontrol`` command-line tool: one module per subcommand, thin over the library (docs/guarantees.md)."""
