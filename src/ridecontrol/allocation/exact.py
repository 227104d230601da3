"""Exact allocator: the global optimum of the allocation problem in closed form.

See :mod:`ridecontrol.allocation.base` for the problem. Steps:

1. rate-limited angle intervals for this step;
2. the T-foil and tab lift-coefficient ranges on them, and the (closest) achievable
   lift coefficients ``(u, v)`` — exact when the demand is reachable;
3. the tab angle from the strictly increasing tab curve (unique);
4. every effective angle ``α_e`` with ``C_LT(α_e) = u`` (one per monotone branch of the
   lift table, so post-stall solutions are not missed);
5. for each ``α_e``, the fin/flap split: the energy is a convex parabola in the fin
   angle along ``fin + τ·flap = α_e`` (see :mod:`ridecontrol.actuators.energy`), so the
   minimiser is its vertex clamped to the feasible fin interval;
6. the least-energy candidate.

All scalar ``math`` — no numpy in the hot path.
"""

from __future__ import annotations

from .base import AllocationResult, Allocator, closest_lift_coefficients, make_result

__all__ = ["ExactAllocator"]


class ExactAllocator(Allocator):
    """Global minimum-energy allocation (closest achievable first if unreachable).

    ``iterations`` of a result counts the candidate effective angles examined; ``reachable``
    says whether the demand lies within this step's limits.

    Parameters
    ----------
    actuators : ActuatorSet, optional
        Actuators to allocate to; default the wpc86 set at its design speed.
    """

    def _solve(self, f: float, m: float, prev: tuple[float, float, float], dt: float) -> AllocationResult:
        """The closed-form optimum (steps 1–6 of the module docstring) of a validated request."""
        act = self.actuators
        lo_, hi_, rate = act.limits.lower, act.limits.upper, act.limits.rate
        a1, a2, a3 = prev
        f0, f1 = max(lo_[0], a1 - rate[0] * dt), min(hi_[0], a1 + rate[0] * dt)
        p0, p1 = max(lo_[1], a2 - rate[1] * dt), min(hi_[1], a2 + rate[1] * dt)
        t0, t1 = max(lo_[2], a3 - rate[2] * dt), min(hi_[2], a3 + rate[2] * dt)
        tau = act.tau
        e0, e1 = f0 + tau * p0, f1 + tau * p1
        tcurve, fcurve = act.tfoil.lift, act.tab.lift
        u, v, reachable = closest_lift_coefficients(act, f, m, tcurve.range_on(e0, e1),
                                                    (fcurve.value(t0), fcurve.value(t1)))
        tabs = fcurve.inverse_on(v, t0, t1)
        tab = tabs[0] if tabs else (t0 if abs(fcurve.value(t0) - v) <= abs(fcurve.value(t1) - v) else t1)

        k1, k2 = act.stiffness[0], act.stiffness[1]
        c1, c2 = 1.0 + act.friction[0], 1.0 + act.friction[1]
        inv_dt2 = 1.0 / (dt * dt)
        j1, j2 = act.inertia[0] * inv_dt2, act.inertia[1] * inv_dt2
        # vertex of the convex parabola E(fin) along fin + τ·flap = α_e (its denominator is constant)
        denom = c1 * (k1 + 2 * j1) + c2 * (k2 + 2 * j2) / (tau * tau)
        lin = 2 * c1 * j1 * a1 - 2 * c2 * j2 * a2 / tau
        quad_e = c2 * (k2 + 2 * j2) / (tau * tau)

        candidates = tcurve.inverse_on(u, e0, e1)
        if not candidates:  # round-off at an interval end: take the nearer end
            candidates = [e0 if abs(tcurve.value(e0) - u) <= abs(tcurve.value(e1) - u) else e1]
        best_energy = float("inf")
        best = (a1, a2)
        for e in candidates:
            lo = max(f0, e - tau * p1)
            hi = min(f1, e - tau * p0)
            if lo > hi:  # only from round-off when α_e sits on an interval corner
                lo = hi = min(max(e - tau * p0, f0), f1)
            fin = (lin + quad_e * e) / denom
            fin = lo if fin < lo else hi if fin > hi else fin
            flap = (e - fin) / tau
            flap = p0 if flap < p0 else p1 if flap > p1 else flap
            d1, d2 = fin - a1, flap - a2
            energy = (c1 * (0.5 * k1 * (fin * fin - a1 * a1) + j1 * d1 * d1)
                      + c2 * (0.5 * k2 * (flap * flap - a2 * a2) + j2 * d2 * d2))
            if energy < best_energy:
                best_energy, best = energy, (fin, flap)
        return make_result(act, f, m, prev, (best[0], best[1], tab), dt, len(candidates), reachable)
