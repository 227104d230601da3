"""Budget-matched RMS tuning of the PD baseline (the like-for-like comparison of issue 5)."""

import control
import numpy as np
import pytest

from ridecontrol.design.baseline_tuning import tune_baseline_rms
from ridecontrol.design.case import design_case
from ridecontrol.design.heave_pitch_loop import closed_loop_rms
from ridecontrol.errors import InputError
from ridecontrol.model.dofs import CONTROL_INPUTS, MOTIONS
from ridecontrol.model.statespace import vessel_statespace
from ridecontrol.vessel.vessel import Vessel


@pytest.fixture(scope="module")
def case(synthetic_hydro):
    return design_case(Vessel("synthetic", synthetic_hydro).at(21.0), 3.25, 9.7, sea_state_number=5)


def test_rms_pd_keeps_its_budget_is_stable_and_improves_with_budget(case):
    # The optimum respects the RMS demand budget (0.5 % slack of the penalty), stabilises the nominal loop, and a
    # larger budget can only lower the optimal mean-square motion (the feasible set grows; 2 % search slack).
    small = tune_baseline_rms(case, np.array([2e5, 5e6]), n_starts=3)
    large = tune_baseline_rms(case, np.array([8e5, 2e7]), n_starts=3)
    for tuned, budget in ((small, [2e5, 5e6]), (large, [8e5, 2e7])):
        rms = closed_loop_rms(case.coefficients, tuned.controller.system, case.encounter_grid, case.motion_density)
        assert np.all(rms["demand"] <= np.array(budget) * 1.005)
        G = vessel_statespace(case.coefficients)[list(MOTIONS), list(CONTROL_INPUTS)]
        assert control.feedback(G, tuned.controller.system, sign=1).poles().real.max() < 0
    assert large.objective <= small.objective * 1.02
    assert large.objective < 2.0  # better than no control: (1)² + (1)²


def test_rms_pd_rejects_a_bad_budget(case):
    with pytest.raises(InputError, match="demand_budget"):
        tune_baseline_rms(case, np.array([-1.0, 1.0]))
