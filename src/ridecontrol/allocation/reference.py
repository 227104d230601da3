"""Brute-force dense-search references for checking allocators (slow; not for control loops).

:func:`dense_search_allocate` finds the least-energy angles that meet a *reachable*
demand using only the forward models (``ActuatorSet.lifts`` and
``ActuatorSet.driving_energy``), not the lift-table inverses or the convexity the
exact allocator relies on:

* the demand fixes the two lifts (F_T, F_F) by the 2×2 linear map (exact);
* the tab angle: sign changes of ``F_F(tab) − F_F*`` on a dense grid, then bisection;
* the T-foil: a dense fin × flap grid over the rate-limited box; every sign change of
  ``F_T(fin, flap) − F_T*`` along flap is bisected to a root, giving points on the
  equality manifold; the least-energy point is kept and the fin grid is zoomed
  (±2 cells, same density) around it ``zooms`` times.

:func:`dense_search_residual` is the reference for unreachable demands: the least
weighted residual over a dense 3-D grid of the rate-limited box.
"""

from __future__ import annotations

import numpy as np

from ..actuators.actuator_set import ActuatorSet

__all__ = ["dense_search_allocate", "dense_search_residual"]


def _bisect_roots(func, lo: np.ndarray, hi: np.ndarray, iterations: int, tol: float) -> np.ndarray:
    """Vectorised bisection of func on brackets [lo, hi] with a sign change.

    An end where |func| ≤ tol is itself the root (kept exactly).
    """
    lo0, hi0 = lo, hi
    g_lo = g_lo0 = func(lo)
    g_hi = func(hi)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        g_mid = func(mid)
        left = np.sign(g_mid) == np.sign(g_lo)
        lo = np.where(left, mid, lo)
        g_lo = np.where(left, g_mid, g_lo)
        hi = np.where(left, hi, mid)
    return np.where(np.abs(g_lo0) <= tol, lo0, np.where(np.abs(g_hi) <= tol, hi0, 0.5 * (lo + hi)))


def _grid_brackets(values: np.ndarray, tol: float) -> np.ndarray:
    """Mask of j along the last axis where values[..., j] and values[..., j+1] bracket zero.

    Values within ``tol`` of zero count as zero, so a root exactly on a grid point (e.g.
    a demand made by angles at a corner of the box) is not lost to round-off.
    """
    v = np.where(np.abs(values) <= tol, 0.0, values)
    return (v[..., :-1] * v[..., 1:]) <= 0.0


def dense_search_allocate(actuators: ActuatorSet, demand: tuple[float, float],
                          previous: tuple[float, float, float], dt: float, *, n_fin: int = 801,
                          n_flap: int = 801, n_tab: int = 4001, zooms: int = 2,
                          bisections: int = 60) -> tuple[tuple[float, float, float], float] | None:
    """Least-energy angles for a reachable demand by dense search.

    Parameters
    ----------
    actuators : ActuatorSet
        The actuator models.
    demand, previous, dt
        As for an allocator.
    n_fin, n_flap, n_tab : int
        Grid sizes over the rate-limited intervals.
    zooms : int
        Number of ±2-cell zooms of the fin grid around the best point.
    bisections : int
        Bisection steps per bracketed root.

    Returns
    -------
    (angles, energy) or None
        None when the grid finds no angles meeting the demand (unreachable).
    """
    f, m, prev, dt = actuators.validate_request(demand, previous, dt)
    (f0, f1), (p0, p1), (t0, t1) = actuators.feasible_intervals(prev, dt)
    ft_req, ff_req = actuators.lifts_for((f, m))

    def tab_gap(t: np.ndarray) -> np.ndarray:
        z = np.zeros_like(t)
        return actuators.lifts(np.stack([z, z, t], axis=-1))[..., 1] - ff_req

    tabs = np.linspace(t0, t1, n_tab)
    g = tab_gap(tabs)
    tol_f = 1e-12 * actuators.tab_force_per_cl
    idx = np.nonzero(_grid_brackets(g, tol_f))[0]
    if idx.size == 0:
        return None
    tab = float(_bisect_roots(tab_gap, tabs[idx[:1]], tabs[idx[:1] + 1], bisections, tol_f)[0])

    flaps = np.linspace(p0, p1, n_flap)
    tol_t = 1e-12 * actuators.tfoil_force_per_cl

    def points_for(fins: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        fin_g, flap_g = np.meshgrid(fins, flaps, indexing="ij")
        z = np.zeros_like(fin_g)
        gap = actuators.lifts(np.stack([fin_g, flap_g, z], axis=-1))[..., 0] - ft_req
        i, j = np.nonzero(_grid_brackets(gap, tol_t))
        if i.size == 0:
            return np.empty(0), np.empty(0)
        fin_i = fins[i]

        def gap_flap(y: np.ndarray) -> np.ndarray:
            zz = np.zeros_like(y)
            return actuators.lifts(np.stack([fin_i, y, zz], axis=-1))[..., 0] - ft_req

        return fin_i, _bisect_roots(gap_flap, flaps[j], flaps[j + 1], bisections, tol_t)

    fins = np.linspace(f0, f1, n_fin)
    best = None
    for level in range(zooms + 1):
        fin_pts, flap_pts = points_for(fins)
        if fin_pts.size:
            angles = np.stack([fin_pts, flap_pts, np.full_like(fin_pts, tab)], axis=-1)
            energy = actuators.driving_energy(prev, angles, dt)
            k = int(np.argmin(energy))
            if best is None or energy[k] < best[1]:
                best = (tuple(float(x) for x in angles[k]), float(energy[k]))
        if best is None:
            return None
        h = (fins[-1] - fins[0]) / max(len(fins) - 1, 1)
        centre = best[0][0]
        fins = np.linspace(max(f0, centre - 2 * h), min(f1, centre + 2 * h), n_fin)
    return best


def dense_search_residual(actuators: ActuatorSet, demand: tuple[float, float],
                          previous: tuple[float, float, float], dt: float, *, n: int = 61) -> float:
    """Least weighted residual ``hypot(ΔF/F_s, ΔM/M_s)`` over an n³ grid of the rate-limited box.

    Parameters
    ----------
    actuators : ActuatorSet
        The actuator model.
    demand : (float, float)
        Demanded force [N] and moment [N m].
    previous : (float, float, float)
        Angles at the start of the step [rad].
    dt : float
        Step length [s].
    n : int
        Grid points along each angle.

    Returns
    -------
    float
        The least residual found on the grid.
    """
    f, m, prev, dt = actuators.validate_request(demand, previous, dt)
    axes = [np.linspace(lo, hi, n) for lo, hi in actuators.feasible_intervals(prev, dt)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    fm = actuators.force_moment(grid)
    r = np.hypot((fm[:, 0] - f) / actuators.force_scale, (fm[:, 1] - m) / actuators.moment_scale)
    return float(r.min())
