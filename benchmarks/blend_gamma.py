"""Benchmark: nominal H∞ level of the three design objectives, with and without SB10AD's padding.

On wpc86 (41 kn, SSN 5, default weights, unscaled performance weights) prints the optimal
γ of ``hinf_synthesis`` on the nominal generalised plant of ``motions``, ``bow-msi`` and
``blend``, and the γ the same bisection reaches when the exogenous inputs are not padded
(:func:`ridecontrol.robust.hinf.pad_exogenous_inputs` replaced by the identity): SB10AD
declares every γ below ~134 inadmissible on the blend plant without the padding.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/blend_gamma.py
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from unittest import mock  # noqa: E402

from ridecontrol import load_vessel  # noqa: E402
from ridecontrol.constants import KNOT  # noqa: E402
from ridecontrol.design.case import design_case  # noqa: E402
from ridecontrol.design.plant import weighted_generalised_plant  # noqa: E402
from ridecontrol.design.weights import OBJECTIVES  # noqa: E402
from ridecontrol.robust import hinf  # noqa: E402
from ridecontrol.waves import nato_sea_state  # noqa: E402


def main() -> None:
    """Print the nominal γ of each objective, padded and not."""
    vessel, sea = load_vessel("wpc86"), nato_sea_state(5)
    case = design_case(vessel.at(41 * KNOT), sea.hs, sea.tp, sea_state_number=5)
    for objective in OBJECTIVES:
        P = weighted_generalised_plant(case, objective=objective, x_point=float(vessel.x_bow),
                                       performance_scale=1.0).nominal
        padded = hinf.hinf_synthesis(P, 2, 2).gamma
        with mock.patch.object(hinf, "pad_exogenous_inputs", lambda P, nmeas, ncon: P):
            plain = hinf.hinf_synthesis(P, 2, 2).gamma
        print(f"{objective:<8} {P.noutputs - 2} performance outputs, {P.ninputs - 2} exogenous inputs: "
              f"gamma {padded:.4f} (without padding {plain:.4f})")


if __name__ == "__main__":
    main()
