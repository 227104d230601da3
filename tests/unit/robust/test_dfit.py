"""Tests of the stable, minimum-phase D-scale fits (ridecontrol.robust.dfit)."""

from __future__ import annotations

import control
import numpy as np
import pytest

from ridecontrol.errors import InputError
from ridecontrol.robust.dfit import fit_dscale, minimum_phase_phase
from ridecontrol.robust.freqresp import freqresp

OMEGA = np.logspace(-3, 3, 100)


def known_dscale() -> control.TransferFunction:
    """A stable, minimum-phase, biproper 3rd-order D(s) with a complex pole pair.

    Zeros: −0.75 ± 0.433j, −10; poles: −0.25 ± 0.371j, −1; D(∞) = 2.
    """
    return control.tf([2.0, 3.0, 1.5], [1.0, 0.5, 0.2]) * control.tf([1.0, 10.0], [1.0, 1.0])


def response(sys, omega: np.ndarray = OMEGA) -> np.ndarray:
    return freqresp(control.ss(sys), omega)[:, 0, 0]


def test_bode_phase_of_a_minimum_phase_function() -> None:
    """Bode's gain–phase relation: the phase computed from |D| alone equals the phase of
    the minimum-phase D(s) to 2e-3 rad over six decades (grid step 0.005 in ln ω)."""
    H = response(known_dscale())
    phase = minimum_phase_phase(OMEGA, np.abs(H))
    np.testing.assert_allclose(phase, np.unwrap(np.angle(H)), atol=2e-3)


def test_fit_recovers_a_known_dscale() -> None:
    """|D| of a known 3rd-order D(s) is fitted with order 3 (the smallest within 1e-2
    log error: order 2 misses by ~4e-2), peak log-magnitude error < 1e-3, and its poles
    and zeros are recovered to 1 % of their modulus."""
    fit = fit_dscale(OMEGA, np.abs(response(known_dscale())), tol=1e-2)
    assert fit.order == 3
    assert fit.error < 1e-3
    true_zeros = np.array([-0.75 + 0.4330127j, -0.75 - 0.4330127j, -10.0])
    true_poles = np.roots([1.0, 0.5, 0.2]).tolist() + [-1.0]
    for got, true in ((fit.zeros, true_zeros), (fit.poles, np.array(true_poles))):
        for r in true:
            assert np.min(np.abs(got - r)) < 0.01 * abs(r)
    assert fit.gain == pytest.approx(2.0, rel=1e-2)


def test_fit_is_stable_minimum_phase_and_inverse_is_exact() -> None:
    """The fitted D and D⁻¹ both have all poles in the open left half-plane (so D is
    stable and minimum-phase), and D·D⁻¹ = 1 on the grid to 1e-10."""
    fit = fit_dscale(OMEGA, np.abs(response(known_dscale())), tol=1e-2)
    assert np.all(np.linalg.eigvals(fit.system.A).real < 0)
    assert np.all(np.linalg.eigvals(fit.inverse.A).real < 0)
    prod = response(fit.system) * response(fit.inverse)
    np.testing.assert_allclose(prod, 1.0, atol=1e-10)


def test_non_minimum_phase_magnitude_gives_reflected_fit() -> None:
    """|(s − 1)(s + 5)/((s + 2)(s + 0.1))| is also the magnitude of the minimum-phase
    (s + 1)(s + 5)/((s + 2)(s + 0.1)): the fit must have a zero at −1 (1 %), not +1, and
    match the magnitude to 1e-3 in ln|D|."""
    G = control.tf([1.0, 4.0, -5.0], np.polymul([1.0, 2.0], [1.0, 0.1]))
    fit = fit_dscale(OMEGA, np.abs(response(G)), tol=1e-3)
    assert np.all(fit.zeros.real < 0)
    assert np.min(np.abs(fit.zeros + 1.0)) < 0.01
    assert fit.error < 1e-3


def test_constant_data_gives_order_zero() -> None:
    """A constant d = 3.7 is fitted exactly by the static D = 3.7 (order 0)."""
    fit = fit_dscale(OMEGA, np.full(OMEGA.size, 3.7))
    assert fit.order == 0
    assert fit.gain == pytest.approx(3.7, rel=1e-12)
    assert fit.error < 1e-12


def test_fixed_order_is_honoured() -> None:
    """``order=k`` returns a fit of exactly order k (here 2), stable and minimum-phase."""
    fit = fit_dscale(OMEGA, np.abs(response(known_dscale())), order=2)
    assert fit.order == 2
    assert np.all(fit.poles.real < 0) and np.all(fit.zeros.real < 0)


@pytest.mark.parametrize("omega,d,field", [
    (np.array([1.0, 0.5]), np.array([1.0, 1.0]), "omega"),
    (np.array([1.0, 2.0]), np.array([1.0, -1.0]), "d"),
    (np.array([1.0, 2.0]), np.array([1.0, np.nan]), "d"),
])
def test_bad_data_raise_input_error(omega: np.ndarray, d: np.ndarray, field: str) -> None:
    """Non-increasing frequencies and non-positive or non-finite scalings are rejected."""
    with pytest.raises(InputError, match=field):
        fit_dscale(omega, d)
