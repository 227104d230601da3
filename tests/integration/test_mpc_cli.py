"""`ridecontrol design --controller mpc` then `simulate --controller-file` end to end (the MPC design file flies).

Moved from tests/unit/optimal/test_mpc.py (a CLI design and a 100 s closed loop are integration).
"""


def test_cli_flies_an_mpc_design_file(tmp_path, monkeypatch):
    """`design --controller mpc` writes a design file that `simulate --controller-file` accepts and flies
    (the pre-run check of controller files reads MPC designs too), within every limit."""
    from click.testing import CliRunner

    from ridecontrol.cli.main import _register, cli

    _register()
    monkeypatch.chdir(tmp_path)
    runner = CliRunner()
    made = runner.invoke(cli, ["design", "--controller", "mpc", "--speed-kn", "41", "--sea-state", "5",
                               "--output", "K_mpc.nc"])
    assert made.exit_code == 0, made.output
    flown = runner.invoke(cli, ["simulate", "--controller-file", "K_mpc.nc", "--sea-state", "5", "--speed-kn", "41",
                                "--duration", "100", "--no-progress", "--output", "m.nc"])
    assert flown.exit_code == 0, flown.output
    assert "unreachable demands 0 of" in flown.output
