"""`table4` twice on one output folder with other options: the changed cases are computed again (issue 10, item 3).

Moved from tests/unit/study/test_cache_keys.py (two CLI studies end to end are integration).
"""

import shutil

import xarray as xr
from click.testing import CliRunner

from helpers.study import seed_design_cache
from ridecontrol.cli.main import _register, cli

_register()


def test_table4_on_an_existing_outdir_with_other_options_recomputes(synthetic_hydro_file, tmp_path, monkeypatch):
    # The case: `table4 --duration 60 --seed 7 --allocator pinv` on an existing outdir returned the old table.
    monkeypatch.chdir(tmp_path)
    shutil.copy(synthetic_hydro_file, "syn.nc")
    seed_design_cache("syn.nc", [30.0, 41.0], "cache")
    common = ["table4", "--vessel", "syn.nc", "--design-cache", "cache", "--outdir", "t4", "--jobs", "1"]
    first = CliRunner().invoke(cli, [*common, "--cases", "4:30", "--duration", "100"])
    assert first.exit_code == 0, first.output
    second = CliRunner().invoke(cli, [*common, "--cases", "4:30,5:41", "--duration", "110", "--seed", "7",
                                      "--allocator", "pinv"])
    assert second.exit_code == 0, second.output
    assert "ssn4_30.00kn" in second.output and "computing it again" in second.output
    with xr.open_dataset("t4/table4.nc") as ds:
        assert (float(ds.attrs["duration"]), int(ds.attrs["seed"])) == (110.0, 7)
        assert ds.attrs["allocator"] == "PseudoInverseAllocator" and ds.sizes["case"] == 2
        assert '"duration": 110.0' in ds.attrs["options_json"]
