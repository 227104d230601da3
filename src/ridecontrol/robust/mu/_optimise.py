"""Batched optimisers of the μ bounds that know nothing of μ: a 1-D convex minimiser and BFGS.

Both work on a stack of independent problems (one per matrix of a frequency stack),
share each batched evaluation between the rows still iterating and stop row by row.

* :func:`minimise_convex` — bracketing minimisation of convex functions of one
  variable from slopes (subgradients), exact at kinks; the all-complex upper bound
  with one free scale (:mod:`._upper_complex`) uses it.
* :func:`bfgs_stage` — BFGS with Armijo backtracking, one inverse Hessian per row; the
  soft-max stages of the general upper bound (:mod:`._upper`) use it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: an oracle of a batched convex function of one variable:
#: ``oracle(rows, t) -> (value, slope, extra)``, ``extra`` (len(rows), k) any side data
Oracle = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass
class Bracket:
    """Per row: the best point of a 1-D convex minimisation and its final bracket.

    Parameters
    ----------
    t, f : ndarray (F,)
        Best point and value met.
    s : ndarray (F,)
        The slope at the best point.
    e : ndarray (F, k)
        The oracle's side data at the best point.
    ta, fa, sa, ea : ndarray
        Left end (slope ``sa ≤ 0``), its value, slope and oracle side data (F, k).
    tb, fb, sb, eb : ndarray
        Right end (slope ``sb ≥ 0``), likewise; ``ta = tb = t`` where the minimum is
        at a box limit or a zero slope was met.
    converged : ndarray of bool (F,)
        Where the optimality gap closed (or the bracket collapsed) within the
        iteration cap.
    """

    t: np.ndarray
    f: np.ndarray
    s: np.ndarray
    e: np.ndarray
    ta: np.ndarray
    fa: np.ndarray
    sa: np.ndarray
    ea: np.ndarray
    tb: np.ndarray
    fb: np.ndarray
    sb: np.ndarray
    eb: np.ndarray
    converged: np.ndarray

    def take(self, rows: np.ndarray, t: np.ndarray, f: np.ndarray, s: np.ndarray,
             e: np.ndarray) -> None:
        """Fold new evaluations of ``rows`` into the brackets and best points (in place).

        Parameters
        ----------
        rows : ndarray of int
            Rows evaluated.
        t, f, s, e : ndarray
            Points, values, slopes and side data.
        """
        better = f < self.f[rows]
        rb = rows[better]
        self.t[rb], self.f[rb], self.s[rb], self.e[rb] = t[better], f[better], s[better], e[better]
        left = (s <= 0) & (t >= self.ta[rows])
        right = (s >= 0) & (t <= self.tb[rows])
        for side, (tt, ff, ss, ee) in ((left, (self.ta, self.fa, self.sa, self.ea)),
                                       (right, (self.tb, self.fb, self.sb, self.eb))):
            r = rows[side]
            tt[r], ff[r], ss[r], ee[r] = t[side], f[side], s[side], e[side]


def _cut(br: Bracket, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tangent-line intersection (a kink's Newton point), its lower bound, and the slope secant.

    Parameters
    ----------
    br : Bracket
        Brackets (both slopes finite, ``sa < 0 < sb``).
    rows : ndarray of int
        Rows.

    Returns
    -------
    t_cut, lower, t_sec
        The intersection of the two end tangents, the value there (a lower bound of
        the minimum, by convexity) and the zero of the slopes' linear interpolant.
    """
    ta, fa, sa = br.ta[rows], br.fa[rows], br.sa[rows]
    tb, fb, sb = br.tb[rows], br.fb[rows], br.sb[rows]
    ds = sb - sa
    t_cut = np.clip((fa - fb - sa * ta + sb * tb) / ds, ta, tb)
    lower = np.minimum(fa + sa * (t_cut - ta), fb + sb * (t_cut - tb))
    t_sec = np.clip(ta - sa * (tb - ta) / ds, ta, tb)
    return t_cut, lower, t_sec


def _expand(oracle: Oracle, br: Bracket, limit: float) -> None:
    """Step away from each start, doubling, until the slope changes sign or the box ends.

    Parameters
    ----------
    oracle : Oracle
        The function.
    br : Bracket
        Holds the starts (``ta = tb = t``) and is updated in place.
    limit : float
        Box ``|t| ≤ limit``.
    """
    direction = np.where(br.sa < 0, 1.0, np.where(br.sa > 0, -1.0, 0.0))
    h = np.ones_like(br.t)
    todo = np.flatnonzero(direction != 0)
    # the start's slope sits at both ends; make the far end open
    br.tb[direction > 0], br.sb[direction > 0] = np.inf, np.inf
    br.ta[direction < 0], br.sa[direction < 0] = -np.inf, -np.inf
    while todo.size:
        t = np.clip(br.t[todo] + direction[todo] * h[todo], -limit, limit)
        f, s, e = oracle(todo, t)
        br.take(todo, t, f, s, e)
        at_limit = np.abs(t) >= limit
        found = direction[todo] * s >= 0
        stop = found | at_limit
        # a minimum on the box limit: collapse the bracket there
        edge = todo[at_limit & ~found]
        for tt, ff, ss, ee in ((br.ta, br.fa, br.sa, br.ea), (br.tb, br.fb, br.sb, br.eb)):
            tt[edge], ff[edge] = br.t[edge], br.f[edge]
            ss[edge] = 0.0
            ee[edge] = e[at_limit & ~found]
        h[todo] *= 2.0
        todo = todo[~stop]


def minimise_convex(oracle: Oracle, t0: np.ndarray, *, limit: float = 40.0, rtol: float = 1e-13,
                    max_iter: int = 60) -> Bracket:
    """Batched minimisation of convex functions of one variable from slopes (subgradients).

    Each row keeps a bracket ``[ta, tb]`` with ``slope(ta) ≤ 0 ≤ slope(tb)`` and
    evaluates, per iteration and in one batched oracle call, the intersection of the
    two end tangents (Newton's point for a kink, where two smooth branches cross) and
    two points straddling it by the kink's position uncertainty (gap over slope, so
    that both ends move in) and the zero of the slope secant (superlinear at a smooth minimum), plus the midpoint
    when the last iteration shrank the bracket by less than half. By convexity the
    best value f(t) exceeds the minimum by at most ``f(t) − lower`` (``lower`` the
    value at the tangent intersection) and by at most ``|f'(t)| (tb − ta)``; a row
    stops when the smaller is within ``rtol`` (relative) of f(t).

    Parameters
    ----------
    oracle : Oracle
        ``oracle(rows, t) -> (value, slope, extra)``.
    t0 : ndarray (F,)
        Starts.
    limit : float
        The variable stays in ``[−limit, limit]``.
    rtol : float
        Relative optimality gap at which a row stops.
    max_iter : int
        Iteration cap after the bracketing.

    Returns
    -------
    Bracket
        Best points and final brackets.
    """
    F = t0.shape[0]
    t = np.clip(np.asarray(t0, dtype=float), -limit, limit)
    f, s, e = oracle(np.arange(F), t)
    br = Bracket(t.copy(), f.copy(), s.copy(), e.copy(), t.copy(), f.copy(), s.copy(), e.copy(),
                 t.copy(), f.copy(), s.copy(), e.copy(), np.zeros(F, dtype=bool))
    _expand(oracle, br, limit)
    active = (br.sa < 0) & (br.sb > 0) & (br.tb > br.ta)
    br.converged[~active] = True
    poor = np.zeros(F, dtype=bool)
    for _ in range(max_iter):
        rows = np.flatnonzero(active)
        if rows.size == 0:
            break
        t_cut, lower, t_sec = _cut(br, rows)
        # f(t) − f* ≤ min(f(t) − lower, |f'(t)| (tb − ta)) by convexity, t* ∈ [ta, tb]
        slack = np.minimum(br.f[rows] - lower, np.abs(br.s[rows]) * (br.tb[rows] - br.ta[rows]))
        done = slack <= rtol * np.abs(br.f[rows])
        active[rows[done]] = False
        br.converged[rows[done]] = True
        keep = ~done
        rows, t_cut, t_sec, gap = rows[keep], t_cut[keep], t_sec[keep], (br.f[rows] - lower)[keep]
        if rows.size == 0:
            break
        width = br.tb[rows] - br.ta[rows]
        # straddle the tangent intersection by the kink's position uncertainty, so that
        # both ends of the bracket move in (one end alone would stall the lower bound)
        slope_min = np.maximum(np.minimum(-br.sa[rows], br.sb[rows]), 1e-300)
        delta = np.clip(gap / slope_min, 1e-15 * (1.0 + np.abs(t_cut)), 0.25 * width)
        mid = rows[poor[rows]]
        pts_rows = np.concatenate([rows, rows, rows, rows, mid])
        pts = np.concatenate([t_cut, np.maximum(t_cut - delta, br.ta[rows]), np.minimum(t_cut + delta, br.tb[rows]),
                              t_sec, 0.5 * (br.ta[mid] + br.tb[mid])])
        fv, sv, ev = oracle(pts_rows, pts)
        # fold in one point per row at a time (fancy assignment keeps only the last duplicate)
        for chunk in np.split(np.arange(pts.size), np.cumsum([rows.size] * 4)):
            br.take(pts_rows[chunk], pts[chunk], fv[chunk], sv[chunk], ev[chunk])
        new_width = br.tb[rows] - br.ta[rows]
        poor[rows] = new_width > 0.5 * width
        stop = np.concatenate([pts_rows[sv == 0], rows[~(new_width > 1e-15 * (1.0 + np.abs(br.t[rows])))]])
        active[stop] = False
        br.converged[stop] = True
    return br


Evaluator = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]
Recorder = Callable[[np.ndarray, np.ndarray, np.ndarray], None]


def _quasi_newton_direction(Hinv: np.ndarray, g: np.ndarray, ia: np.ndarray
                            ) -> tuple[np.ndarray, np.ndarray]:
    """BFGS direction ``−H⁻¹ g`` of the rows ``ia``, steepest descent where it is not downhill.

    Parameters
    ----------
    Hinv : ndarray (F, p, p)
        Inverse-Hessian approximations; rows that fall back to steepest descent are
        reset to the identity in place.
    g : ndarray (F, p)
        Gradients.
    ia : ndarray of int
        Rows still iterating.

    Returns
    -------
    d, slope
        Directions (len(ia), p) and directional derivatives ``d·g`` (len(ia),).
    """
    p = g.shape[1]
    d = -np.einsum("fij,fj->fi", Hinv[ia], g[ia])
    slope = np.einsum("fi,fi->f", d, g[ia])
    bad = slope >= 0.0
    if bad.any():
        Hinv[ia[bad]] = np.eye(p)
        d[bad] = -g[ia[bad]]
        slope[bad] = -np.einsum("fi,fi->f", g[ia[bad]], g[ia[bad]])
    return d, slope


def _armijo_backtrack(evaluate: Evaluator, record: Recorder, x: np.ndarray, f: np.ndarray,
                      g: np.ndarray, ia: np.ndarray, d: np.ndarray, slope: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Batched Armijo backtracking (factor 0.3, at most 30 trials) along ``d``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(rows, x) -> (f, grad, lam_max)``.
    record : callable
        ``record(rows, lam_max, x)`` on every evaluation.
    x, f, g : ndarray
        Current iterates (F, p), values (F,) and gradients (F, p).
    ia : ndarray of int
        Rows searched.
    d, slope : ndarray
        Directions (len(ia), p) and their slopes (len(ia),).

    Returns
    -------
    step, f_new, g_new, accepted
        Final step lengths, the values and gradients there, and which rows found a
        sufficient decrease.
    """
    # cap trial steps at e^5 in any scaling so the first trial cannot overflow
    step = np.minimum(1.0, 5.0 / np.maximum(np.abs(d).max(axis=1), 1e-300))
    accepted = np.zeros(ia.size, dtype=bool)
    f_new = f[ia].copy()
    g_new = g[ia].copy()
    for _ls in range(30):
        todo = np.flatnonzero(~accepted)
        if todo.size == 0:
            break
        it = ia[todo]
        xt = x[it] + step[todo, None] * d[todo]
        ft, gt, lt = evaluate(it, xt)
        record(it, lt, xt)
        ok = np.isfinite(ft) & (ft <= f[it] + 1e-4 * step[todo] * slope[todo])
        accepted[todo[ok]] = True
        f_new[todo[ok]] = ft[ok]
        g_new[todo[ok]] = gt[ok]
        step[todo[~ok]] *= 0.3
    return step, f_new, g_new, accepted


def _bfgs_update(Hinv: np.ndarray, rows: np.ndarray, s_vec: np.ndarray, y_vec: np.ndarray
                 ) -> None:
    """BFGS update of the inverse Hessians of ``rows`` in place (skipped where s·y ≤ 0).

    Parameters
    ----------
    Hinv : ndarray (F, p, p)
        Inverse-Hessian approximations.
    rows : ndarray of int
        Rows that took a step.
    s_vec, y_vec : ndarray (len(rows), p)
        Steps and gradient changes.
    """
    sy = np.einsum("fi,fi->f", s_vec, y_vec)
    upd = sy > 1e-12 * np.sqrt(np.einsum("fi,fi->f", s_vec, s_vec) *
                               np.einsum("fi,fi->f", y_vec, y_vec))
    if upd.any():
        Hu = Hinv[rows[upd]]
        su, yu, rho = s_vec[upd], y_vec[upd], 1.0 / sy[upd]
        Hy = np.einsum("fij,fj->fi", Hu, yu)
        yHy = np.einsum("fi,fi->f", yu, Hy)
        Hu = (Hu - rho[:, None, None] * (np.einsum("fi,fj->fij", Hy, su) +
                                         np.einsum("fi,fj->fij", su, Hy))
              + ((rho ** 2 * yHy + rho)[:, None, None]) * np.einsum("fi,fj->fij", su, su))
        Hinv[rows[upd]] = Hu


def bfgs_stage(evaluate: Evaluator, x0: np.ndarray, Hinv: np.ndarray, record: Recorder,
                max_iter: int, rtol: float) -> np.ndarray:
    """Batched BFGS minimisation of a smooth function per row (the μ upper bound: the soft-max at fixed sharpness).

    Every matrix runs its own BFGS (own inverse Hessian ``Hinv``, updated in place, and
    own Armijo backtracking); they share the batched eigen-decompositions. A matrix
    stops when its value improves by less than ``rtol`` (relative) on two successive
    steps, or when the line search fails.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(rows, x) -> (f, grad, lam_max)`` for the matrices ``rows``.
    x0 : ndarray (F, p)
        Start.
    Hinv : ndarray (F, p, p)
        Inverse-Hessian approximations, updated in place.
    record : callable
        ``record(rows, lam_max, x)``: called on every evaluation (keeps the best).
    max_iter : int
        Iteration cap.
    rtol : float
        A matrix stops after two successive steps with a relative gain below it.

    Returns
    -------
    ndarray (F, p)
        The last BFGS iterates.
    """
    F = x0.shape[0]
    x = x0.copy()
    rows_all = np.arange(F)
    f, g, lam = evaluate(rows_all, x)
    record(rows_all, lam, x)
    active = np.ones(F, dtype=bool)
    slow = np.zeros(F, dtype=int)
    for _ in range(max_iter):
        ia = np.flatnonzero(active)
        if ia.size == 0:
            break
        d, slope = _quasi_newton_direction(Hinv, g, ia)
        step, f_new, g_new, accepted = _armijo_backtrack(evaluate, record, x, f, g, ia, d, slope)
        # a line search that cannot decrease the smoothed value means convergence
        active[ia[~accepted]] = False
        io = ia[accepted]
        s_vec = step[accepted, None] * d[accepted]
        _bfgs_update(Hinv, io, s_vec, g_new[accepted] - g[io])
        gain = (f[io] - f_new[accepted]) / np.maximum(np.abs(f[io]), 1e-300)
        x[io] = x[io] + s_vec
        f[io] = f_new[accepted]
        g[io] = g_new[accepted]
        slow[io] = np.where(gain < rtol, slow[io] + 1, 0)
        active[io[slow[io] >= 2]] = False
    return x
