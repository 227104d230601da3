"""One limit check: the summary and the report check a run against the limits it was flown with."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from ridecontrol.model.particulars import WPC86_ACTUATORS
from ridecontrol.report.limits import run_limits
from ridecontrol.simulation.closedloop import LIMIT_ATTRS, flown_limits, limit_excess


def _fin_ramp(rate_deg_s: float, recorded_rate_deg_s: float | None) -> xr.Dataset:
    """A fin moving at a constant rate for 1 s (dt 0.01 s), optionally recording a rate limit it was flown with."""
    t = np.arange(0.0, 1.0001, 0.01)
    ds = xr.Dataset({"fin_angle": ("time", np.radians(rate_deg_s) * t), "flap_angle": ("time", 0.0 * t),
                     "tab_angle": ("time", np.radians(5.0) + 0.0 * t)}, coords={"time": t})
    if recorded_rate_deg_s is not None:
        lower, upper = np.radians([-15.0, -15.0, 0.0]), np.radians([15.0, 15.0, 15.0])
        rate = np.radians([recorded_rate_deg_s] * 3)
        ds.attrs.update(dict(zip(LIMIT_ATTRS, (list(lower), list(upper), list(rate)))))
    return ds


def test_the_report_uses_the_recorded_limits_not_the_layouts():
    # Fin at 15 °/s flown with a 16 °/s limit: within it, although wpc86's default is 13.5 °/s (exact 0).
    ds = _fin_ramp(15.0, 16.0)
    assert run_limits(ds, WPC86_ACTUATORS)["excess"] == 0.0
    assert limit_excess(ds, flown_limits(ds)) == 0.0


def test_a_record_without_limits_is_checked_against_the_layouts_defaults():
    # wpc86's 13.5 °/s: a 15 °/s ramp exceeds it by 1.5 °/s × 0.01 s per step (rel. 1e-6), in both checks.
    ds = _fin_ramp(15.0, None)
    expected = np.radians(1.5 * 0.01)
    assert run_limits(ds)["excess"] == pytest.approx(expected, rel=1e-6)
    assert limit_excess(ds, flown_limits(ds)) == pytest.approx(expected, rel=1e-6)
