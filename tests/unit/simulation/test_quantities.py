"""The quantity catalogue: each record kind gets its own names, once each, in catalogue order."""

import pytest

from ridecontrol.simulation.quantities import QUANTITIES, quantities_of


def test_a_name_stands_once_per_record():
    keys = [(q.record, q.name) for q in QUANTITIES]
    assert len(keys) == len(set(keys))


def test_driving_energy_is_both_the_logs_running_sum_and_the_summary_total():
    assert "cumulative" in quantities_of("actuation")["driving_energy"][1]
    assert "over the record" in quantities_of("summary")["driving_energy"][1]


def test_motion_record_starts_with_the_wave_and_the_two_dofs():
    assert list(quantities_of("motion"))[:3] == ["wave_elevation", "heave", "pitch"]


def test_unknown_record_kind_is_refused():
    with pytest.raises(ValueError, match="record: 'bogus' is not one of actuation, motion, summary"):
        quantities_of("bogus")
