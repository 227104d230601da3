"""The paper's allocator: improved genetic algorithm followed by Hooke–Jeeves pattern search (§5).

Faithful parts (paper eq. 22–26 and §5 text): binary coding; proportional (roulette)
selection; single-point crossover; basic bit mutation; population 100; the adaptive
cosine crossover/mutation rates of eq. 24; the penalty function of eq. 22 with the
augmented objective ``F(X, γ) = f(X) + P(X, γ)``; termination when the population's
mean fitness changes by less than 0.01 over five successive generations; then
Hooke–Jeeves pattern search (exploratory moves along the axes, pattern moves along
the last successful displacement, step reduction) from the GA's best point.

Interpretation (the paper leaves these open; all are parameters of
:class:`GeneticPatternParameters`):

* Rates. Eq. 24 has an upper rate (P_c1, P_v1: for individuals at or worse than the
  mean fitness) and a lower one (P_c2, P_v2: reached by the best individual).
  "T_start 0.4, T_end 0.8" are read as the crossover rates at the two ends of the
  cosine: P_c2 = 0.4 for the best individual and P_c1 = 0.8 at the mean and worse.
  "Initial crossover and mutation 0.3 and 0.2" are the rates of the first generation
  (before any selection) and the mutation upper rate P_v1 = 0.2. "Ratio 0.25" is
  P_v2/P_v1, so P_v2 = 0.05. Mutation probabilities are per individual; a mutating
  individual has one random bit flipped ("basic bit mutation"). The best individual
  is carried over unchanged (elitism) so the best fitness never worsens.
* Variables and constraints. Each chromosome codes ``(α_e, w, α_tab)`` with 16 bits
  each: the T-foil effective angle ``α_e = fin + τ·flap``, the split ``w ∈ [0, 1]`` of
  the fin/flap segment that is feasible for that α_e, and the tab angle, each over
  its rate-limited range. Every chromosome therefore decodes into angles inside the
  angle and rate limits (eq. 26's inequalities hold by construction, so the
  ``g_j`` terms of eq. 22 are zero and the answer can never leave the limits).
  The two equality constraints of eq. 26 are written in the equivalent form
  ``F_T = F_T*``, ``F_F = F_F*`` (the inverse of the 2×2 lift-position map) and
  penalised as ``γ·(|F_T − F_T*| + |F_F − F_F*|)/F_s``; the energy is normalised by
  ``ActuatorSet.energy_scale``. This makes the penalty separable in the coded
  variables, which is what lets the axis-wise pattern search converge onto the
  constraint manifold.
* Termination: the mean of F(X, γ) over a penalised population keeps moving by more
  than 0.01 because of mutants, so the paper's criterion seldom fires early; a cap of
  ``max_generations = 10`` keeps a call within about 5 ms and the pattern search does
  the final convergence.
* Unreachable demands: the penalty's minimiser (per-lift clamping), which differs
  from the exact allocator's weighted closest point.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from ..actuators.actuator_set import ActuatorSet
from ..errors import InputError
from .base import AllocationResult, Allocator, judged_result

__all__ = ["GeneticPatternAllocator", "GeneticPatternParameters", "adaptive_rate"]


@dataclass(frozen=True)
class GeneticPatternParameters:
    """Parameters of :class:`GeneticPatternAllocator` (paper values as defaults).

    Parameters
    ----------
    population : int
        Population size (paper: 100), even.
    bits : int
        Bits per coded variable.
    initial_crossover, initial_mutation : float
        Rates of the first generation (paper: 0.3, 0.2).
    crossover_high, crossover_low : float
        Eq. 24's P_c1 (mean and worse) and P_c2 (best) (paper "T_end" 0.8, "T_start" 0.4).
    mutation_high : float
        Eq. 24's P_v1 (paper: 0.2).
    ratio : float
        P_v2 / P_v1 (paper: 0.25).
    penalty : float
        γ of eq. 22 (chosen: 100, far above the normalised Lagrange multipliers, ~1).
    tolerance : float
        Stop when the mean fitness varies by less than this over ``stall_generations``
        successive generations (paper: 0.01 over five).
    stall_generations : int
        See ``tolerance``.
    max_generations : int
        Cap on generations (not in the paper; 10 keeps a call near 5 ms).
    pattern_initial_step : float
        Hooke–Jeeves initial step as a fraction of each variable's range.
    pattern_reduction : float
        Step reduction factor after a failed exploration.
    pattern_tolerance : float
        Stop when every step is below this fraction of its range.
    pattern_max_evaluations : int
        Cap on pattern-search objective evaluations.
    """

    population: int = 100
    bits: int = 16
    initial_crossover: float = 0.3
    initial_mutation: float = 0.2
    crossover_high: float = 0.8
    crossover_low: float = 0.4
    mutation_high: float = 0.2
    ratio: float = 0.25
    penalty: float = 100.0
    tolerance: float = 0.01
    stall_generations: int = 5
    max_generations: int = 10
    pattern_initial_step: float = 1e-2
    pattern_reduction: float = 0.25
    pattern_tolerance: float = 1e-6
    pattern_max_evaluations: int = 2000

    def __post_init__(self) -> None:
        if self.population < 4 or self.population % 2:
            raise InputError("population", f"must be an even number >= 4, got {self.population}")
        if not 2 <= self.bits <= 21:
            raise InputError("bits", f"must be in [2, 21] (three genes in 64 bits), got {self.bits}")
        for name in ("initial_crossover", "initial_mutation", "crossover_high", "crossover_low",
                     "mutation_high", "ratio"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise InputError(name, f"must be a probability in [0, 1], got {v}")
        if not self.penalty > 0:
            raise InputError("penalty", f"must be > 0, got {self.penalty}")
        if not 0.0 < self.pattern_reduction < 1.0:
            raise InputError("pattern_reduction", f"must be in (0, 1), got {self.pattern_reduction}")
        if self.stall_generations < 1 or self.max_generations < 1:
            raise InputError("max_generations", "generation counts must be >= 1")

    @property
    def mutation_low(self) -> float:
        """Eq. 24's P_v2 = ratio · P_v1."""
        return self.ratio * self.mutation_high


def adaptive_rate(fitness: np.ndarray, f_min: float, f_avg: float, high: float, low: float) -> np.ndarray:
    """Eq. 24: ``high`` for fitness worse than the mean, a cosine down to ``low`` at the best.

    For minimisation, ``f ≤ f_avg``: ``(high − low)/2·cos(π (f − f_avg)/(f_min − f_avg)) + (high + low)/2``
    (equal to ``high`` at the mean and ``low`` at the minimum).

    Parameters
    ----------
    fitness : ndarray
        Fitness of each individual (lower is better).
    f_min, f_avg : float
        Best and mean fitness of the population.
    high, low : float
        Rate given to the individuals at or worse than the mean, and to the best.

    Returns
    -------
    ndarray
        The crossover or mutation rate of each individual.
    """
    span = f_min - f_avg
    if span < 0.0:
        cosine = 0.5 * (high - low) * np.cos((np.pi / span) * (fitness - f_avg)) + 0.5 * (high + low)
    else:  # every individual equal: all are "the best"
        cosine = low
    return np.where(fitness <= f_avg, cosine, high)


class _Problem:
    """The penalised objective of one allocation request, vectorised and scalar."""

    def __init__(self, act: ActuatorSet, f: float, m: float, prev: tuple[float, float, float], dt: float,
                 penalty: float) -> None:
        self.act, self.prev, self.dt = act, prev, dt
        (self.f0, self.f1), (self.p0, self.p1), (self.t0, self.t1) = act.feasible_intervals(prev, dt)
        tau = self.tau = act.tau
        self.e0, self.e1 = self.f0 + tau * self.p0, self.f1 + tau * self.p1
        self.ft_req, self.ff_req = act.lifts_for((f, m))
        self.kt, self.kf = act.tfoil_force_per_cl, act.tab_force_per_cl
        self.e_scale = 1.0 / act.energy_scale
        self.pen = penalty / act.force_scale
        self.lower = (self.e0, 0.0, self.t0)
        self.upper = (self.e1, 1.0, self.t1)
        inv_dt2 = 1.0 / (dt * dt)
        self.c = tuple(1.0 + x for x in act.friction)
        self.k = act.stiffness
        self.j = tuple(x * inv_dt2 for x in act.inertia)
        self.tvalue, self.fvalue = act.tfoil.lift.value, act.tab.lift.value
        # energy as a quadratic polynomial per surface: c[(K/2 + J) x² − 2J a x + (J − K/2) a²]
        self.quad_a = tuple(c * (0.5 * k + j) for c, k, j in zip(self.c, self.k, self.j))
        self.quad_b = tuple(-2.0 * c * j * a for c, j, a in zip(self.c, self.j, prev))
        self.quad_c = sum(c * (j - 0.5 * k) * a * a for c, k, j, a in zip(self.c, self.k, self.j, prev))
        self.value = self._make_value()
        """Augmented objective F(X, γ) of eq. 22 at (α_e, w, tab) (scalar)."""
        self.tangles = np.asarray(act.tfoil.lift.angles)
        self.tcoefs = np.asarray(act.tfoil.lift.coefficients)
        self.fangles = np.asarray(act.tab.lift.angles)
        self.fcoefs = np.asarray(act.tab.lift.coefficients)

    def angles(self, e: float, w: float, t: float) -> tuple[float, float, float]:
        """Decode (α_e, w, tab) into (fin, flap, tab) inside the rate-limited box."""
        tau = self.tau
        lo = max(self.f0, e - tau * self.p1)
        hi = min(self.f1, e - tau * self.p0)
        if lo > hi:
            lo = hi = min(max(e - tau * self.p0, self.f0), self.f1)
        fin = lo + w * (hi - lo)
        flap = min(max((e - fin) / tau, self.p0), self.p1)
        return fin, flap, min(max(t, self.t0), self.t1)

    def _make_value(self):
        """Build the scalar objective as a closure over local constants (the pattern search's hot path)."""
        tau, inv_tau, p0, p1, f0, f1 = self.tau, 1.0 / self.tau, self.p0, self.p1, self.f0, self.f1
        qa0, qa1, qa2 = self.quad_a
        qb0, qb1, qb2 = self.quad_b
        qc, e_scale, pen = self.quad_c, self.e_scale, self.pen
        kt, kf, ft_req, ff_req = self.kt, self.kf, self.ft_req, self.ff_req
        ta, tc = self.act.tfoil.lift.angles, self.act.tfoil.lift.coefficients
        fa, fc = self.act.tab.lift.angles, self.act.tab.lift.coefficients
        tp1, tp0 = tau * p1, tau * p0
        bisect_right = bisect.bisect_right

        def value(e: float, w: float, t: float) -> float:
            lo = e - tp1
            if lo < f0:
                lo = f0
            hi = e - tp0
            if hi > f1:
                hi = f1
            if hi < lo:
                hi = lo
            fin = lo + w * (hi - lo)
            flap = (e - fin) * inv_tau
            flap = p0 if flap < p0 else p1 if flap > p1 else flap
            energy = (qa0 * fin + qb0) * fin + (qa1 * flap + qb1) * flap + (qa2 * t + qb2) * t + qc
            i = bisect_right(ta, e) - 1  # the coded ranges lie inside both tables
            ct = tc[i] + (e - ta[i]) * (tc[i + 1] - tc[i]) / (ta[i + 1] - ta[i])
            j = bisect_right(fa, t) - 1
            if j >= len(fa) - 1:
                j = len(fa) - 2
            cf = fc[j] + (t - fa[j]) * (fc[j + 1] - fc[j]) / (fa[j + 1] - fa[j])
            g1 = kt * ct - ft_req
            g2 = kf * cf - ff_req
            return energy * e_scale + pen * ((g1 if g1 > 0 else -g1) + (g2 if g2 > 0 else -g2))

        return value

    def values(self, z: np.ndarray) -> np.ndarray:
        """Augmented objective for coded values z in [0, 1]^3, shape (n, 3) (vectorised)."""
        tau = self.tau
        e = self.e0 + z[:, 0] * (self.e1 - self.e0)
        t = self.t0 + z[:, 2] * (self.t1 - self.t0)
        lo = np.maximum(e - tau * self.p1, self.f0)
        hi = np.maximum(np.minimum(e - tau * self.p0, self.f1), lo)
        fin = lo + z[:, 1] * (hi - lo)
        flap = np.minimum(np.maximum((e - fin) / tau, self.p0), self.p1)
        qa, qb = self.quad_a, self.quad_b
        energy = ((qa[0] * fin + qb[0]) * fin + (qa[1] * flap + qb[1]) * flap
                  + (qa[2] * t + qb[2]) * t + self.quad_c)
        gap = (np.abs(self.kt * np.interp(e, self.tangles, self.tcoefs) - self.ft_req)
               + np.abs(self.kf * np.interp(t, self.fangles, self.fcoefs) - self.ff_req))
        return energy * self.e_scale + self.pen * gap


class GeneticPatternAllocator(Allocator):
    """Minimum-energy allocation by the paper's improved GA plus Hooke–Jeeves pattern search.

    ``iterations`` of a result is the GA generations plus the pattern-search iterations;
    ``reachable`` says whether the answer meets the demand to 1e-6 of the force/moment scales.

    Parameters
    ----------
    actuators : ActuatorSet, optional
        Actuators to allocate to; default the wpc86 set at its design speed.
    parameters : GeneticPatternParameters, optional
        Algorithm parameters (paper values by default).
    seed : int or numpy.random.Generator, optional
        Seed of the allocator's random generator; the sequence of calls is
        reproducible for a given seed.
    """

    def __init__(self, actuators: ActuatorSet | None = None,
                 parameters: GeneticPatternParameters | None = None,
                 seed: int | np.random.Generator | None = 0) -> None:
        super().__init__(actuators)
        self.parameters = parameters if parameters is not None else GeneticPatternParameters()
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)

    def _solve(self, f: float, m: float, prev: tuple[float, float, float], dt: float) -> AllocationResult:
        """GA on the coded box, then pattern search from its best, for a validated request."""
        act = self.actuators
        prob = _Problem(act, f, m, prev, dt, self.parameters.penalty)
        z_best, generations = self._genetic(prob)
        x0 = tuple(prob.lower[i] + z_best[i] * (prob.upper[i] - prob.lower[i]) for i in range(3))
        x, hj_iterations = self._pattern_search(prob, x0)
        angles = tuple(float(v) for v in prob.angles(*x))
        return judged_result(act, f, m, prev, angles, dt, generations + hj_iterations)

    # ------------------------------------------------------------------ GA
    def _genetic(self, prob: _Problem) -> tuple[np.ndarray, int]:
        """Run the improved GA; return the best coded point in [0, 1]^3 and the generation count.

        A chromosome is one unsigned 64-bit integer holding the three ``bits``-bit
        genes (α_e, w, tab) from the most significant end, so crossover and bit
        mutation are integer mask operations on the whole population at once.
        """
        par, rng = self.parameters, self.rng
        n, bits = par.population, par.bits
        length = 3 * bits
        one = np.uint64(1)
        gene_mask = np.uint64((1 << bits) - 1)
        shifts = np.array([2 * bits, bits, 0], dtype=np.uint64)
        scale = 1.0 / ((1 << bits) - 1)
        pop = rng.integers(0, 1 << length, size=n, dtype=np.uint64)
        means: list[float] = []
        best_chrom, best_fit = pop[0], math.inf
        half = n // 2
        inv_n = 1.0 / n
        generation = 0
        for generation in range(1, par.max_generations + 1):
            z = ((pop[:, None] >> shifts) & gene_mask) * scale
            fit = prob.values(z)
            k = int(fit.argmin())
            f_min, f_max = float(fit[k]), float(fit.max())
            if f_min < best_fit:
                best_fit, best_chrom = f_min, pop[k]
            f_avg = float(fit.sum()) * inv_n
            means.append(f_avg)
            recent = means[-par.stall_generations:]
            if len(means) >= par.stall_generations and max(recent) - min(recent) < par.tolerance:
                break
            draws = rng.random(4 * n)  # one call: selection, crossover (do, point), mutation (do, bit)
            # proportional selection for minimisation: weight by the distance to the worst
            cum = np.cumsum((f_max - fit) + (1e-9 * (f_max - f_min) + 1e-300))
            parents = np.minimum(np.searchsorted(cum, draws[:n] * cum[-1]), n - 1)
            chrom, pfit = pop[parents], fit[parents]
            a, b = chrom[:half], chrom[half:]
            if generation == 1:
                pc, pv = par.initial_crossover, par.initial_mutation
            else:
                pc = adaptive_rate(np.minimum(pfit[:half], pfit[half:]), f_min, f_avg,
                                   par.crossover_high, par.crossover_low)
                pv = adaptive_rate(pfit, f_min, f_avg, par.mutation_high, par.mutation_low)
            # single-point crossover: the genes after the cut point (1 … length−1) are swapped
            cut = (draws[n + half:2 * n] * (length - 1)).astype(np.uint64) + one
            tail = ((one << cut) - one) * (draws[n:n + half] < pc)
            swap = (a ^ b) & tail
            children = np.concatenate([a ^ swap, b ^ swap])
            # basic bit mutation: one random bit of each mutating individual flips
            bit = (draws[3 * n:] * length).astype(np.uint64)
            children ^= (one << bit) * (draws[2 * n:3 * n] < pv)
            children[0] = best_chrom  # elitism
            pop = children
        z_best = ((np.uint64(best_chrom) >> shifts) & gene_mask) * scale
        return z_best, generation

    # ------------------------------------------------------------------ Hooke–Jeeves
    def _pattern_search(self, prob: _Problem, x0: tuple[float, float, float]
                        ) -> tuple[tuple[float, float, float], int]:
        """Hooke–Jeeves from x0 in (α_e, w, tab); returns the point and the iteration count."""
        par = self.parameters
        lower, upper = prob.lower, prob.upper
        width = [upper[i] - lower[i] for i in range(3)]
        step = [par.pattern_initial_step * w for w in width]
        tol = [par.pattern_tolerance * w for w in width]
        value = prob.value
        evaluations = 0

        def clamp(x: list[float]) -> list[float]:
            return [min(max(x[i], lower[i]), upper[i]) for i in range(3)]

        def explore(base: list[float], f_base: float) -> tuple[list[float], float]:
            """Exploratory moves: +step then −step along each axis, keeping any improvement."""
            nonlocal evaluations
            x = base[:]
            fx = f_base
            for i in range(3):
                xi, s = x[i], step[i]
                for trial in (min(xi + s, upper[i]), max(xi - s, lower[i])):
                    if trial == xi:
                        continue
                    x[i] = trial
                    ft = value(x[0], x[1], x[2])
                    evaluations += 1
                    if ft < fx:
                        fx = ft
                        break
                else:
                    x[i] = xi
            return x, fx

        x = list(x0)
        fx = value(*x)
        iterations = 0
        while evaluations < par.pattern_max_evaluations:
            iterations += 1
            y, fy = explore(x, fx)
            if fy < fx:
                while evaluations < par.pattern_max_evaluations:
                    xp = clamp([2 * y[i] - x[i] for i in range(3)])
                    x, fx = y, fy
                    fp = value(*xp)
                    evaluations += 1
                    z, fz = explore(xp, fp)
                    if fz < fx:
                        y, fy = z, fz
                    else:
                        break
            else:
                if all(step[i] <= tol[i] for i in range(3)):
                    break
                step = [s * par.pattern_reduction for s in step]
        return (x[0], x[1], x[2]), iterations
