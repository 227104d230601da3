"""Baseline: pseudo-inverse of the linearised actuator model, then clipping to the limits.

The lifts are linearised about zero angles, ``F_T ≈ F_T0 + b_T·(fin + τ·flap)`` and
``F_F ≈ b_F·tab`` (slopes of the first table segments at 0), giving
``(F, M) ≈ d0 + B·(fin, flap, tab)``. The angles are the minimum-norm solution
``B⁺·(demand − d0)`` clipped to this step's angle and rate limits. It ignores the
energy, the nonlinear curves and the one-sided tab, which is what the optimal
allocators are compared against.
"""

from __future__ import annotations

import numpy as np

from ..actuators.actuator_set import ActuatorSet
from .base import AllocationResult, Allocator, judged_result

__all__ = ["PseudoInverseAllocator"]


class PseudoInverseAllocator(Allocator):
    """Linearised pseudo-inverse allocation with clipping.

    ``iterations`` of a result is 1; ``reachable`` reports whether the clipped answer meets the
    demand to 1e-6 of the force/moment scales.

    Parameters
    ----------
    actuators : ActuatorSet, optional
        Actuators to allocate to; default the wpc86 set at its design speed.
    """

    def __init__(self, actuators: ActuatorSet | None = None) -> None:
        super().__init__(actuators)
        act = self.actuators
        tcurve, fcurve = act.tfoil.lift, act.tab.lift
        bt = act.tfoil_force_per_cl * tcurve.slope(0.0)
        bf = act.tab_force_per_cl * fcurve.slope(0.0)
        xt, xf, tau = act.tfoil.x, act.tab.x, act.tau
        ft0 = act.tfoil_force_per_cl * tcurve.value(0.0)
        ff0 = act.tab_force_per_cl * fcurve.value(0.0)
        b = np.array([[bt, tau * bt, bf], [-xt * bt, -xt * tau * bt, -xf * bf]])
        self._offset = (ft0 + ff0, -xt * ft0 - xf * ff0)
        self._pinv = tuple(tuple(float(v) for v in row) for row in np.linalg.pinv(b))

    def _solve(self, f: float, m: float, prev: tuple[float, float, float], dt: float) -> AllocationResult:
        """``B⁺·(demand − d0)`` clipped to this step's angle and rate limits."""
        act = self.actuators
        df, dm = f - self._offset[0], m - self._offset[1]
        angles = []
        for row, (lo, hi) in zip(self._pinv, act.feasible_intervals(prev, dt)):
            x = row[0] * df + row[1] * dm
            angles.append(lo if x < lo else hi if x > hi else x)
        return judged_result(act, f, m, prev, (angles[0], angles[1], angles[2]), dt, 1)
