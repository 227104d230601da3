"""The μ-analysis worst case of the coefficient box (study.worst_case)."""

import numpy as np

from helpers.controllers import damper
from ridecontrol.robust.freqresp import freqresp
from ridecontrol.study.controllers import DesignPoint
from ridecontrol.study.worst_case import robust_stability_loop, worst_case_delta
from ridecontrol.uncertainty.lft import N_DELTA
from ridecontrol.vessel.vessel import load_vessel
from ridecontrol.waves import nato_sea_state


def test_worst_case_delta_lies_on_the_box_boundary_and_makes_the_loop_singular(synthetic_hydro_file, tmp_path):
    # A rate damper on the synthetic vessel: its Δ-loop has a finite robust-stability μ at some frequency.
    vessel = load_vessel(synthetic_hydro_file)
    point = DesignPoint(speed=21.09, sea_state=nato_sea_state(5), uncertainty=0.2)
    controller = tmp_path / "pd.nc"
    damper("pd").save(controller)
    grid = np.logspace(-1, np.log10(30.0), 12)
    delta, mu_lower, omega = worst_case_delta(vessel, point, controller, grid)
    # Inside the box and on its boundary: max |δ_i| = 1.
    assert delta.shape == (N_DELTA,)
    np.testing.assert_allclose(np.max(np.abs(delta)), 1.0, rtol=0, atol=1e-12)
    assert mu_lower > 0.0 and omega in grid
    # The returned direction, shrunk to σ̄ = 1/μ, destabilises the loop at that frequency: det(I − M Δ) = 0.
    m = freqresp(robust_stability_loop(vessel, point, controller), np.array([omega]))[0]
    assert abs(np.linalg.det(np.eye(N_DELTA) - m @ np.diag(delta) / mu_lower)) < 1e-8
    # Any smaller perturbation along it leaves I − M Δ regular.
    assert abs(np.linalg.det(np.eye(N_DELTA) - m @ np.diag(delta) * (0.5 / mu_lower))) > 1e-3
