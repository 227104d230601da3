"""Froude scaling (SPEC §2): lengths ×λ, times and speeds ×√λ, forces ×λ³, moments ×λ⁴, angles unchanged."""

import math

import pytest

from ridecontrol.errors import InputError
from ridecontrol.scaling import FROUDE_POWER, FroudeScale


@pytest.mark.parametrize(("units", "expected"), [("m", 16.0), ("s", 4.0), ("m/s", 4.0), ("N", 4096.0),
                                                 ("N m", 65536.0), ("rad", 1.0), ("m/s^2", 1.0), ("rad/s", 0.25)])
def test_factor_is_the_froude_power_of_the_scale(units, expected):
    # λ = 16 makes every factor an exact power of two, so the comparison is exact
    assert FroudeScale(16.0).factor(units) == expected


@pytest.mark.parametrize("units", sorted(FROUDE_POWER))
def test_model_and_full_scale_are_inverse(units):
    scale = FroudeScale(22.0)
    assert scale.to_model(scale.to_full(3.7, units), units) == pytest.approx(3.7, rel=1e-15)


def test_half_powers_use_the_exact_square_root():
    # times and speeds scale by √λ; math.sqrt is correctly rounded, pow(λ, 0.5) need not be
    assert FroudeScale(22.0).to_full(1.0, "s") == math.sqrt(22.0)
    assert FroudeScale(22.0).to_model(5.0, "m/s") == 5.0 / math.sqrt(22.0)


def test_unknown_units_are_refused_with_the_known_ones():
    with pytest.raises(InputError, match="units: 'furlong'.*m/s"):
        FroudeScale(22.0).factor("furlong")


def test_scale_must_be_positive():
    with pytest.raises(InputError, match="model_scale"):
        FroudeScale(0.0)


def test_every_catalogued_quantity_has_froude_scaling_or_none_needed():
    # model-scale output (simulate --model-scale) converts each variable by its units
    from ridecontrol.simulation.quantities import QUANTITIES
    unscaled = {"%"}
    assert {q.units for q in QUANTITIES} - unscaled <= set(FROUDE_POWER)
