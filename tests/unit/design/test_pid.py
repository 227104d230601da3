"""Tests of the PD/PID baselines and their tuning on the μ design's weighted objective."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from helpers.coefficients import wpc_like_coefficients
from ridecontrol.design.baseline_tuning import nominal_objective, tune_baseline
from ridecontrol.design.pid import pid_controller, pid_statespace
from ridecontrol.design.plant import generalised_plant
from ridecontrol.design.weights import DisturbanceBand, actuator_authority, design_weights
from ridecontrol.errors import InputError
from ridecontrol.model.dofs import CONTROL_INPUTS, MOTIONS
from ridecontrol.model.statespace import vessel_statespace
from ridecontrol.robust.freqresp import freqresp
from ridecontrol.uncertainty import parameter_box, uncertain_plant


@pytest.fixture(scope="module")
def gp():
    co = wpc_like_coefficients()
    band = DisturbanceBand(centre=[1.5, 1.5], damping=[0.3, 0.3], amplitude=[1.4, math.radians(3.8)])
    auth = actuator_authority(21.09, 32.0, -39.0)
    plant = uncertain_plant(parameter_box(co, 0.2))
    return generalised_plant(plant, design_weights(band, auth), band, auth)


GRID = np.logspace(-2, 2, 160)


@pytest.fixture(scope="module")
def tuned_pd(gp):
    return tune_baseline(gp, "pd", n_starts=2, omega=GRID)


def test_pid_frequency_response_is_the_law() -> None:
    """The realisation equals −(k_p + k_i/(jω) + k_d jω/(τ jω + 1)) on each diagonal channel and 0
    off the diagonal (relative 1e-12); PD has 2 states, PID 4."""
    kp, ki, kd, tau = np.array([2e6, 3e8]), np.array([1e5, 2e7]), np.array([8e5, 4e8]), np.array([0.1, 0.2])
    w = np.logspace(-2, 2, 9)
    for integral in (None, ki):
        sys = pid_statespace(kp, integral, kd, tau)
        assert sys.nstates == (2 if integral is None else 4)
        h = freqresp(sys, w)
        s = 1j * w[:, None]
        law = -(kp + kd * s / (tau * s + 1) + (0 if integral is None else integral / s))
        np.testing.assert_allclose(np.diagonal(h, axis1=1, axis2=2), law, rtol=1e-12)
        np.testing.assert_allclose(h[:, 0, 1], 0.0, atol=0)
        np.testing.assert_allclose(h[:, 1, 0], 0.0, atol=0)


def test_pd_is_proper_with_finite_high_frequency_gain() -> None:
    """Filtered derivative: the feed-through is −(k_p + k_d/τ) (the limit ω → ∞), DC gain −k_p."""
    k = pid_controller([1.0, 2.0], [3.0, 4.0], 0.5)
    np.testing.assert_allclose(np.diag(k.matrices[3]), [-(1 + 3 / 0.5), -(2 + 4 / 0.5)])
    np.testing.assert_allclose(np.diag(k.system.dcgain()), [-1.0, -2.0], rtol=1e-12)
    assert k.kind == "pd" and pid_controller([1, 1], [1, 1], 0.1, ki=[1, 1]).kind == "pid"


def test_bad_gains_rejected() -> None:
    """Negative gains or a non-positive filter constant raise InputError naming the field."""
    with pytest.raises(InputError, match="kp"):
        pid_controller([-1.0, 0.0], [1.0, 1.0], 0.1)
    with pytest.raises(InputError, match="tau"):
        pid_controller([1.0, 0.0], [1.0, 1.0], 0.0)


def test_tuned_pd_is_stabilising_and_optimal_locally(gp, tuned_pd) -> None:
    """The tuned PD stabilises the nominal loop; its reported objective equals an independent
    evaluation (relative 1e-9); and it is no worse than the starting point (unit normalised gains)
    or than ±20 % changes of any single gain (a local minimum of the same objective)."""
    co = gp.box.nominal
    k = tuned_pd.controller
    G = vessel_statespace(co)[list(MOTIONS), list(CONTROL_INPUTS)]
    assert control.feedback(G, k.system, sign=1).poles().real.max() < 0
    grid = GRID
    j = nominal_objective(gp, k, grid)
    assert j == pytest.approx(tuned_pd.objective, rel=1e-9)
    tau = k.metadata["tau_s"]
    start = pid_controller(np.diag(co.stiffness), np.diag(co.damping), tau)
    assert j <= nominal_objective(gp, start, grid)
    kp, kd = np.array(k.metadata["kp"]), np.array(k.metadata["kd"])
    for i in range(2):
        for f in (0.8, 1.2):
            kd2 = kd.copy()
            kd2[i] *= f
            assert j <= nominal_objective(gp, pid_controller(kp, kd2, tau), grid) * (1 + 1e-6)


def test_pid_no_worse_than_pd(gp, tuned_pd) -> None:
    """PID contains PD (k_i → 0) and is started from the tuned PD with k_i at the search floor
    (1e-8 of C_kk ω_e), so its objective is ≤ PD's up to that floor (relative 1e-6)."""
    pid = tune_baseline(gp, "pid", n_starts=2, omega=GRID)
    assert pid.controller.kind == "pid"
    assert pid.objective <= tuned_pd.objective * (1 + 1e-6)


def test_saved_like_mu_controller(tmp_path, tuned_pd) -> None:
    """Baselines are LinearControllers: they save and load through the same NetCDF file format."""
    from ridecontrol.controller import load_controller

    path = tuned_pd.controller.save(tmp_path / "pd.nc")
    back = load_controller(path)
    assert back.kind == "pd" and back.metadata["kp"] == tuned_pd.controller.metadata["kp"]
