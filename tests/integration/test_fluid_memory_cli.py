"""`ridecontrol simulate --plant` end to end: a 20-minute record on the memory or constant plant (issue 9).

Moved from tests/unit/vessel/test_fluid_memory.py (a CLI run over a full record is integration).
"""

import pytest

from ridecontrol import load_vessel
from ridecontrol.constants import KNOT


@pytest.fixture(autouse=True)
def _private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("RIDECONTROL_CACHE", str(tmp_path))


@pytest.mark.parametrize("plant", ["memory", "constant"])
def test_cli_plant_option_flies_the_chosen_plant(tmp_path, plant):
    # `ridecontrol simulate --plant`: the result records the plant, and its RMS heave over 20 minutes is within 5 %
    # of the frequency-domain prediction of that plant (data A(ω), B(ω) for memory; frozen ones for constant) and
    # more than 5 % away from the other plant's prediction (SSN 6, 41 kn, where the two differ 2×).
    import xarray as xr
    from click.testing import CliRunner

    from ridecontrol.cli.main import _register, cli
    from ridecontrol.simulation.frequency_domain import predicted_rms
    from ridecontrol.simulation.scenario import Scenario, design_coefficients
    from ridecontrol.waves import nato_sea_state

    _register()
    out = tmp_path / "run.nc"
    res = CliRunner().invoke(cli, ["simulate", "--sea-state", "6", "--speed-kn", "41", "--duration", "1200",
                                   "--plant", plant, "--output", str(out), "--no-progress"], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        assert ds.attrs["plant"] == plant
        heave = float(ds["heave"].std())
    vessel = load_vessel("wpc86")
    scenario = Scenario(nato_sea_state(6), 41 * KNOT)
    coeffs = design_coefficients(vessel.at(scenario.speed), scenario)
    memory = predicted_rms(vessel.at(scenario.speed), scenario.wave_spectrum())["heave"]
    constant = predicted_rms(vessel.at(scenario.speed), scenario.wave_spectrum(), coeffs)["heave"]
    mine, other = (memory, constant) if plant == "memory" else (constant, memory)
    assert heave == pytest.approx(mine, rel=0.05)
    assert abs(heave / other - 1) > 0.05
