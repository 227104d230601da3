"""D–K (and D–G–K) μ-synthesis that keeps the best iterate.

Generalised plant convention
----------------------------
``P`` is a continuous-time :class:`control.StateSpace` with

* inputs  ``[w_Δ, w, u]``: the uncertainty inputs, the exogenous (performance)
  inputs, then the ``ncon`` control inputs;
* outputs ``[z_Δ, z, y]``: the uncertainty outputs, the performance outputs, then
  the ``nmeas`` measurements.

The controller is ``u = K y`` (positive feedback) and the closed loop
``N = F_l(P, K)`` maps ``[w_Δ, w]`` to ``[z_Δ, z]``. ``blocks`` describes the
structure of the perturbation ``Δ`` with ``[w_Δ, w] = Δ [z_Δ, z]`` in MATLAB
``mussv`` convention, **including the performance block** (normally the last,
a full complex block ``[len(w), len(z)]``): ``[-k, 0]`` a repeated real scalar
``δI_k``, ``[k, 0]`` a repeated complex scalar, ``[r, c]`` an ``r×c`` full complex
block (``r`` rows of ``Δ``, i.e. ``r`` inputs of ``N``; ``c`` outputs of ``N``).
Robust performance holds, for ‖Δ_unc‖∞ < 1, iff ``sup_ω μ(N(jω)) < 1``.

Iteration
---------
1. **K-step**: H∞ synthesis (SLICOT SB10AD, :func:`ridecontrol.robust.hinf.hinf_synthesis`)
   on the D-scaled plant ``diag(D_L, I) P diag(D_R⁻¹, I)``, starting from ``D = I``;
   every accepted controller gives an internally stable loop that achieves its γ.
2. **Analysis**: μ upper bounds of ``N(jω)`` on the frequency grid
   (:func:`ridecontrol.robust.mu.mussv`) with the D-step structure (real scalars
   covered by complex ones) and, with ``real="mixed"``, also with the true real
   structure; the iterate's figure of merit is the peak upper bound of the
   evaluation structure. Lower bounds are computed once at the end, for every
   iterate at its frequencies of highest upper bound (a valid peak lower bound).
3. **D-step**: each block's scalar D scale ``d_i(ω)`` (normalised so that the last
   block's is 1) is fitted by a stable, minimum-phase, biproper ``D_i(s)`` of
   automatically selected order (:func:`ridecontrol.robust.dfit.fit_dscale`),
   weighted by the μ curve so the fit is tight where μ is near its peak.
3a. **D–G step** (``real="mixed"`` with real scalar blocks: D–G–K): the mixed-μ
   certificates of the iterate give, per real block, a disc through ±1 that covers
   its interval; its centre and radius are fitted by stable rational functions, the
   real channels of the plant are closed through them (:mod:`ridecontrol.robust.dgk`)
   and the D scales of the transformed loop are fitted as in 3. The next K-step runs
   on that plant (on ``g_candidates`` variants; the best loop is kept).
4. **Over-relaxation**: after an iteration that lowered the peak, the data fitted
   are ``d_k (d_k/d_{k−1})^β`` (``relaxation = β``, backtracked when it would spoil
   the current loop's scaled peak by more than ``relaxation_slack``). Classical D–K
   (β = 0) stalls near μ ≈ 1.02 on the S&P distillation problem; β = 0.7 reaches 0.98.

The iteration stops after ``max_iter`` K-steps, or when the best peak μ has not
improved by ``rel_improvement`` for ``patience`` consecutive iterations. The
result is the **best** internally stable iterate, never an unstable one.

D–G–K (``real="mixed"``) runs that complex-cover iteration first (its iterates judged
by mixed μ as well), then a D–G phase of up to ``g_iter`` K-steps (3a) that starts
from the complex-cover iterate of lowest mixed μ and has its own ``patience`` count,
on the mixed peak (Young 1996 likewise starts the D–G iteration from a complex D–K
solution). The best stable iterate of both phases by mixed μ is returned, so D–G–K
can only improve on complex-cover D–K's mixed μ.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import control
import numpy as np

from ..errors import InputError, UnstableSystemError
from ..progress import log_progress
from .dfit import DScaleFit, fit_dscale, minimum_phase_phase
from .dgk import GTransform, MobiusTransform, g_transform, mobius_transform
from .freqresp import freqresp
from .hinf import HinfResult, closed_loop_spectral_abscissa, hinf_synthesis
from .interconnect import closed_loop, scale_plant
from .mu import MuResult, mussv, parse_blocks

__all__ = ["MusynIteration", "MusynResult", "musyn", "default_frequency_grid", "scaled_peak"]

logger = logging.getLogger(__name__)

_REAL_MODES = ("complex-cover", "mixed")
#: γ the first (unscaled) K-step's bisection starts from.
_FIRST_GAMMA = 10.0
#: Factors tried on the fitted disc centres in the D–G step (1 = the fit, smaller = nearer the complex cover).
_G_SHRINK = (1.0, 0.5, 0.25)
#: Start factors of the D–G K-step's γ search (:func:`_k_step`); the complex-cover K-step uses (1.0,).
_G_GAMMA_LADDER = (1.0, 1.03, 1.08)
#: How the D–G step covers each real interval by a disc (``musyn(..., g_cover=...)``).
_G_COVERS = {"mobius": mobius_transform, "affine": g_transform}


@dataclass(frozen=True)
class MusynIteration:
    """One D–K iteration (one K-step and the analysis of its closed loop).

    Parameters
    ----------
    iteration : int
        1-based index.
    gamma : float
        γ of the H∞ K-step on the scaled plant.
    mu_upper, mu_lower : float
        Peak μ upper and lower bounds of the closed loop over the grid, for the
        evaluation structure (``real="mixed"``: the true real structure).
    mu_upper_complex : float
        Peak μ upper bound with real blocks covered as complex (what the D-step uses).
    controller_order : int
        States of the controller.
    dscale_orders : tuple of int
        Orders of the D-scale fits the K-step used (one per block, last is 0).
    spectral_abscissa : float
        Largest real part of the closed-loop poles.
    stable : bool
        Whether the closed loop is internally stable.
    wall_time : float
        Seconds spent on this iteration (K-step, analysis and D fit).
    g_scaled : bool
        Whether the K-step used the D–G (real-as-real) scalings of the previous
        iterate (``real="mixed"``) rather than the complex-cover D scalings.
    """

    iteration: int
    gamma: float
    mu_upper: float
    mu_lower: float
    mu_upper_complex: float
    controller_order: int
    dscale_orders: tuple[int, ...]
    spectral_abscissa: float
    stable: bool
    wall_time: float
    g_scaled: bool = False


@dataclass(frozen=True)
class MusynResult:
    """Best iterate of a D–K iteration and the history of all iterations.

    Parameters
    ----------
    K : control.StateSpace
        Controller of the best iterate (``u = K y``).
    mu : float
        Its peak μ upper bound over ``omega`` (evaluation structure).
    mu_lower : float
        Its peak μ lower bound.
    gamma : float
        γ of its K-step.
    best_iteration : int
        1-based index of the best iterate in ``history``.
    history : tuple of MusynIteration
        Every iteration in order.
    closed_loop : control.StateSpace
        ``F_l(P, K)`` of the best iterate.
    omega : numpy.ndarray
        Frequency grid, rad/s.
    mu_upper_curve, mu_lower_curve : numpy.ndarray
        μ bounds of the best closed loop at each frequency.
    dscales : tuple of DScaleFit
        D-scale fits the best K-step was computed with (one per block).
    wall_time : float
        Total seconds.
    """

    K: control.StateSpace
    mu: float
    mu_lower: float
    gamma: float
    best_iteration: int
    history: tuple[MusynIteration, ...]
    closed_loop: control.StateSpace
    omega: np.ndarray
    mu_upper_curve: np.ndarray
    mu_lower_curve: np.ndarray
    dscales: tuple[DScaleFit, ...] = field(repr=False)
    wall_time: float = 0.0

    def history_table(self) -> dict[str, np.ndarray]:
        """The history as columns (a plain dict of arrays, one entry per iteration).

        Returns
        -------
        dict of str to numpy.ndarray
            Keys are the :class:`MusynIteration` field names except ``dscale_orders``.
        """
        names = [n for n in MusynIteration.__dataclass_fields__ if n != "dscale_orders"]
        return {n: np.array([getattr(h, n) for h in self.history]) for n in names}


def _block_pairs(blocks: Sequence[Sequence[int]]) -> np.ndarray:
    """The structure as an (nblk, 2) int array, validated by the one parser (:func:`~.blocks.parse_blocks`)."""
    return parse_blocks(blocks).pairs()


def _block_dims(blocks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of each Δ block (inputs and outputs of N it connects)."""
    rows = np.abs(blocks[:, 0])
    cols = np.where(blocks[:, 1] == 0, rows, blocks[:, 1])
    return rows, cols


def _complex_cover(blocks: np.ndarray) -> np.ndarray:
    """Real repeated scalars ``[-k, 0]`` replaced by complex repeated scalars ``[k, 0]``."""
    cover = blocks.copy()
    cover[:, 0] = np.abs(cover[:, 0])
    return cover


def default_frequency_grid(P: control.StateSpace, points_per_decade: int = 20) -> np.ndarray:
    """Log-spaced grid spanning the plant's dynamics, a decade beyond each end.

    Poles slower than 1e-5 × the fastest (near-integrators in weights) are ignored
    when choosing the low end.

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant.
    points_per_decade : int
        Grid density.

    Returns
    -------
    numpy.ndarray
        Frequencies, rad/s, from a power of ten to a power of ten.
    """
    mags = np.abs(np.linalg.eigvals(np.asarray(P.A, dtype=float))) if P.nstates else np.array([1.0])
    mags = mags[mags > 0] if np.any(mags > 0) else np.array([1.0])
    fastest = mags.max()
    slow = mags[mags >= 1e-5 * fastest].min()
    lo = np.floor(np.log10(0.1 * slow))
    hi = np.ceil(np.log10(10.0 * fastest))
    return np.logspace(lo, hi, int((hi - lo) * points_per_decade) + 1)


def _scalings(fits: Sequence[DScaleFit], rows: np.ndarray, cols: np.ndarray
              ) -> tuple[control.StateSpace, control.StateSpace]:
    """``D_L = diag(D_i I_{c_i})`` (outputs of N) and ``D_R⁻¹ = diag(D_i⁻¹ I_{r_i})`` (inputs)."""
    left = [f.system for f, c in zip(fits, cols) for _ in range(c)]
    right_inv = [f.inverse for f, r in zip(fits, rows) for _ in range(r)]
    return control.append(*left), control.append(*right_inv)


def _identity_fit() -> DScaleFit:
    empty = np.zeros(0, dtype=complex)
    return DScaleFit(order=0, error=0.0, gain=1.0, zeros=empty, poles=empty)


@dataclass(frozen=True)
class _DataScale:
    """Gridded D-scale data in the place of a fit (for the reference peak)."""

    values: np.ndarray

    def magnitude(self, omega: np.ndarray) -> np.ndarray:
        return self.values


def scaled_peak(N_omega: np.ndarray, omega: np.ndarray, fits: Sequence[DScaleFit], rows: np.ndarray,
                cols: np.ndarray) -> float:
    """Peak over the grid of σ̄(D_L(jω) N(jω) D_R(jω)⁻¹) for the fitted scalings.

    This is the H∞ norm (on the grid) that the next K-step starts from with the
    current controller; block phases cancel, so only the magnitudes matter.

    Parameters
    ----------
    N_omega : numpy.ndarray, shape (k, n, m)
        Closed-loop response.
    omega : numpy.ndarray, shape (k,)
        Frequencies, rad/s.
    fits : sequence of DScaleFit
        One fit per block.
    rows, cols : numpy.ndarray
        Rows and columns of each Δ block.

    Returns
    -------
    float
        Peak scaled largest singular value.
    """
    mags = np.stack([f.magnitude(omega) for f in fits], axis=1)
    dl = np.repeat(mags, cols, axis=1)
    dr = np.repeat(mags, rows, axis=1)
    scaled = dl[:, :, None] * N_omega / dr[:, None, :]
    return float(np.max(np.linalg.svd(scaled, compute_uv=False)))


@dataclass(frozen=True)
class _Problem:
    """The synthesis problem as the iteration uses it (validated once)."""

    P: control.StateSpace
    nmeas: int
    ncon: int
    grid: np.ndarray           # design grid
    dense: np.ndarray          # denser, wider grid the fitted scalings are checked on
    blk: np.ndarray            # the structure, MATLAB pairs
    cover: np.ndarray          # its complex cover
    rows: np.ndarray           # rows of each Δ block
    cols: np.ndarray           # columns of each Δ block
    evaluate_mixed: bool       # iterates are judged by mixed μ
    use_g: bool                # D–G steps (real scalar blocks kept real in the K-step)


@dataclass(frozen=True)
class _Settings:
    """The tuning knobs of :func:`musyn` (documented there)."""

    max_iter: int
    max_dscale_order: int
    dscale_tol: float
    relaxation: float
    relaxation_slack: float
    patience: int
    rel_improvement: float
    gamma_tol: float
    weight_power: float
    lower_points: int
    g_candidates: int
    g_iter: int
    g_cover: str


def _check_grid(omega: np.ndarray) -> np.ndarray:
    """Denser grid, one decade wider each side, on which fitted scalings are checked."""
    lo, hi = np.log10(omega[0]) - 1.0, np.log10(omega[-1]) + 1.0
    return np.logspace(lo, hi, 4 * omega.size + 80)


def _select_block_scales(omega: np.ndarray, dscales: np.ndarray, mu_curve: np.ndarray, N_grid: np.ndarray,
                         dense: np.ndarray, N_dense: np.ndarray, rows: np.ndarray, cols: np.ndarray,
                         max_order: int, tol: float, weight_power: float
                         ) -> tuple[tuple[DScaleFit, ...], float]:
    """Lowest common fit order whose scaled peak is within ``(1 + tol)`` of the μ peak.

    The scaled peak is checked on ``dense`` (denser and wider than the fitting
    grid), since the next K-step sees the whole imaginary axis. Returns the fits
    and their scaled peak.
    """
    weight = np.maximum(mu_curve, 0.0) ** weight_power
    weight = weight / weight.max() if weight.max() > 0 else np.ones_like(weight)
    ones = np.ones(dscales.shape[0])
    data = tuple(_DataScale(dscales[:, i]) for i in range(dscales.shape[1] - 1)) + (_DataScale(ones),)
    target = (1.0 + tol) * max(float(mu_curve.max()), scaled_peak(N_grid, omega, data, rows, cols))
    best: tuple[float, tuple[DScaleFit, ...]] | None = None
    phases = [minimum_phase_phase(omega, dscales[:, i]) for i in range(dscales.shape[1] - 1)]
    for order in range(max_order + 1):
        fits = _fit_columns(omega, dscales[:, :-1], weight, order, phases) + (_identity_fit(),)
        peak = scaled_peak(N_dense, dense, fits, rows, cols)
        if best is None or peak < best[0]:
            best = (peak, fits)
        if peak <= target:
            break
    return best[1], best[0]


@dataclass(frozen=True)
class _DStep:
    """Scalings for the next K-step: D fits, and the D–G loop change if used."""

    fits: tuple[DScaleFit, ...]
    predicted: float             # scaled peak the current K reaches on the next K-step's plant
    transform: GTransform | MobiusTransform | None = None
    warm: MuResult | None = None  # complex-cover analysis of the transformed loop


def _dgk_steps(ana: _Analysis, N_omega: np.ndarray, N_dense: np.ndarray, problem: _Problem, settings: _Settings,
               warm: MuResult | None) -> list[_DStep]:
    """D–G steps: fit the real blocks' disc centres and radii, then D scales of the transformed loop.

    One candidate per centre shrink factor (``_G_SHRINK``), sorted by ``predicted``.

    The transformed loop ``N'`` (:mod:`ridecontrol.robust.dgk`) is normalised by the
    current mixed-μ peak β, so its scaled peak is about 1 for the current
    controller and ``predicted`` is in those units (β × it compares with a
    complex-cover prediction).
    """
    grid, dense = problem.grid, problem.dense
    steps: list[_DStep] = []
    for shrink in _G_SHRINK:
        extra = {"complex_curve": ana.upper_complex} if settings.g_cover == "mobius" else {}
        transform = _G_COVERS[settings.g_cover](ana.mixed, ana.upper, grid, dense, shrink=shrink, **extra)
        Np = transform.response(N_omega, grid)
        res = _mussv(Np, problem.cover, warm, lower=False)
        fits, predicted = _select_block_scales(grid, _finite_scalings(res), np.asarray(res.upper, dtype=float), Np,
                                               dense, transform.response(N_dense, dense), problem.rows, problem.cols,
                                               settings.max_dscale_order, settings.dscale_tol, settings.weight_power)
        logger.debug("D-G candidate (shrink %.2f): complex mu of the transformed loop %.4f, with fitted D %.4f",
                     shrink, float(np.max(res.upper)), predicted)
        steps.append(_DStep(fits=fits, predicted=predicted, transform=transform, warm=res))
    return sorted(steps, key=lambda st: st.predicted)


@dataclass(frozen=True)
class _Trial:
    """One K-step and the analysis of its closed loop."""

    step: _DStep
    hres: HinfResult
    N: control.StateSpace
    N_omega: np.ndarray
    ana: _Analysis
    alpha: float


def _best_k_step(problem: _Problem, candidates: Sequence[_DStep], it: int, gamma_tol: float, warm: tuple) -> _Trial:
    """K-step on each candidate scaling; the internally stable loop of lowest peak μ wins.

    Raises the last K-step error if every candidate fails.
    """
    P, nmeas, ncon = problem.P, problem.nmeas, problem.ncon
    best: _Trial | None = None
    error: Exception | None = None
    for step in candidates:
        left, right_inv = _scalings(step.fits, problem.rows, problem.cols)
        plant = P if step.transform is None else step.transform.plant(P, nmeas, ncon)
        # The current K achieves about the predicted norm on the new scaled plant.
        ladder = (1.0,) if step.transform is None else _G_GAMMA_LADDER
        try:
            hres = _k_step(scale_plant(plant, left, right_inv, nmeas, ncon), nmeas, ncon,
                           _FIRST_GAMMA if it == 1 else step.predicted, it > 1, ladder, gamma_tol)
        except (UnstableSystemError, InputError) as err:
            error = err
            continue
        N = closed_loop(P, hres.K, nmeas, ncon)
        N_omega = freqresp(N, problem.grid)
        trial = _Trial(step=step, hres=hres, N=N, N_omega=N_omega,
                       ana=_analyse(N_omega, problem.cover, problem.blk, problem.evaluate_mixed, warm),
                       alpha=closed_loop_spectral_abscissa(N))
        if best is None or _rank(trial) < _rank(best):
            best = trial
    if best is None:
        raise error
    return best


def _k_step(plant: control.StateSpace, nmeas: int, ncon: int, predicted: float, bracket: bool,
            ladder: Sequence[float], gamma_tol: float) -> HinfResult:
    """H∞ K-step started just above ``predicted`` (what the current K reaches), retried higher up the ladder.

    The γ bisection assumes that SB10AD succeeds at every γ above the optimum; on the
    ill-conditioned D–G plants it can fail at an isolated γ (a bracket end), and the
    bisection then settles far above the level the current controller already reaches.
    Each ladder factor ``f`` starts the search at ``1.02 f · predicted``; the first run
    that ends at or below its start is taken, else the lowest γ found.
    """
    best: HinfResult | None = None
    error: Exception | None = None
    for factor in ladder:
        start = predicted * (1.02 * factor if bracket else 1.0)
        try:
            hres = hinf_synthesis(plant, nmeas, ncon, gamma_start=start,
                                  gamma_lower_guess=0.9 * start if bracket else None, gamma_tol=gamma_tol)
        except UnstableSystemError as err:
            error = err
            continue
        if best is None or hres.gamma < best.gamma:
            best = hres
        if best.gamma <= start:
            break
    if best is None:
        raise error
    return best


def _rank(trial: _Trial) -> tuple[bool, float]:
    """Stable loops first, then lower peak μ."""
    return (not trial.alpha < 0.0, float(trial.ana.upper.max()))


def _fit_columns(omega: np.ndarray, dscales: np.ndarray, weight: np.ndarray, order: int,
                 phases: Sequence[np.ndarray]) -> tuple[DScaleFit, ...]:
    """One fit per column; identical columns (symmetric blocks) share one fit."""
    fits: list[DScaleFit] = []
    for i in range(dscales.shape[1]):
        same = [j for j in range(i) if np.array_equal(dscales[:, j], dscales[:, i])]
        fits.append(fits[same[0]] if same else
                    fit_dscale(omega, dscales[:, i], weight=weight, order=order, phase=phases[i]))
    return tuple(fits)


def _check_inputs(P: control.StateSpace, nmeas: int, ncon: int, blocks: np.ndarray, real: str,
                  max_iter: int, omega: np.ndarray) -> None:
    if not isinstance(P, control.StateSpace):
        raise InputError("P", f"must be a control.StateSpace, got {type(P).__name__}")
    rows, cols = _block_dims(blocks)
    nw, nz = P.ninputs - ncon, P.noutputs - nmeas
    if rows.sum() != nw or cols.sum() != nz:
        raise InputError("blocks", f"Δ is {rows.sum()}x{cols.sum()} but P has {nw} inputs [w_Δ, w] and "
                                   f"{nz} outputs [z_Δ, z] besides u and y")
    if real not in _REAL_MODES:
        raise InputError("real", f"must be one of {_REAL_MODES}, got {real!r}")
    if max_iter < 1:
        raise InputError("max_iter", f"must be >= 1, got {max_iter}")
    if omega.ndim != 1 or omega.size < 2 or np.any(omega <= 0) or np.any(np.diff(omega) <= 0):
        raise InputError("omega", "must be a 1-D, strictly increasing array of positive frequencies (rad/s)")


@dataclass
class _Analysis:
    """μ upper-bound analysis of one closed loop on the grid."""

    upper: np.ndarray          # evaluation structure, every frequency
    upper_complex: np.ndarray  # complex cover, every frequency
    dscales: np.ndarray        # (k, n_blocks) complex-cover block scalings
    warm: tuple                # mussv results to warm-start the next analysis
    mixed: MuResult | None = None  # mixed-structure result with its D–G certificates


def _analyse(N_omega: np.ndarray, cover: np.ndarray, blk: np.ndarray, evaluate_mixed: bool,
             warm: tuple) -> _Analysis:
    """Upper bounds (complex cover and, if asked, mixed) and block scalings at every frequency."""
    res_c = _mussv(N_omega, cover, warm[0], lower=False)
    res_e = _mussv(N_omega, blk, warm[1], lower=False) if evaluate_mixed else res_c
    return _Analysis(upper=np.asarray(res_e.upper, dtype=float), upper_complex=np.asarray(res_c.upper, dtype=float),
                     dscales=_finite_scalings(res_c),
                     warm=(res_c, res_e if evaluate_mixed else None, None if len(warm) < 3 else warm[2]),
                     mixed=res_e if evaluate_mixed else None)


def _finite_scalings(result: MuResult) -> np.ndarray:
    """Block scalings of a μ analysis, clipped to [1e-6, 1e6] (NaN → 1).

    Decoupled blocks can give zero or huge scalings; this keeps the fits finite and well posed.
    """
    return np.clip(np.nan_to_num(np.asarray(result.block_scalings(), dtype=float), nan=1.0), 1e-6, 1e6)


def _mussv(M: np.ndarray, blocks: np.ndarray, warm_start, *, lower: bool):
    # Intermediate iterates only steer the D-step: the fast (still certified) upper bound suffices.
    return mussv(M, blocks.tolist(), warm_start=warm_start, lower=lower, fast=not lower)


def _relaxed_target(dscales: np.ndarray, previous: np.ndarray | None, relaxation: float,
                    N_omega: np.ndarray, omega: np.ndarray, rows: np.ndarray, cols: np.ndarray,
                    mu_peak: float, slack: float) -> np.ndarray:
    """Over-relaxed D-scale data ``d (d/d_prev)^β`` (a step beyond ``d`` in ``ln d``).

    β is halved (down to β/8, then 0) until the extrapolated scalings keep the
    current closed loop's scaled peak within ``(1 + slack)`` of its μ peak, so that
    the next K-step can start no worse than that.
    """
    if previous is None or relaxation == 0.0:
        return dscales
    beta = relaxation
    while beta >= relaxation / 8.0:
        target = dscales * (dscales / previous) ** beta
        data = tuple(_DataScale(target[:, i]) for i in range(target.shape[1]))
        if scaled_peak(N_omega, omega, data, rows, cols) <= (1.0 + slack) * mu_peak:
            return target
        beta /= 2.0
    return dscales


def musyn(P: control.StateSpace, nmeas: int, ncon: int, blocks: Sequence[Sequence[int]],
          omega: np.ndarray | None = None, *, max_iter: int = 20, real: str = "complex-cover",
          max_dscale_order: int = 4, dscale_tol: float = 0.01, relaxation: float = 0.7,
          relaxation_slack: float = 0.1, patience: int = 4, rel_improvement: float = 1e-3,
          gamma_tol: float = 1e-3, weight_power: float = 1.0, lower_points: int = 3,
          g_candidates: int = 1, g_iter: int | None = None, g_cover: str = "mobius") -> MusynResult:
    """μ-synthesis by D–K iteration, returning the best internally stable iterate.

    Each iteration is logged (INFO: γ, μ, order, time) and reported as progress on this module's logger.

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant, inputs ``[w_Δ, w, u]``, outputs ``[z_Δ, z, y]`` (see module docs).
    nmeas, ncon : int
        Numbers of measurements ``y`` (last outputs) and control inputs ``u`` (last inputs).
    blocks : sequence of (int, int)
        Structure of Δ (uncertainty blocks and the performance block), MATLAB convention.
    omega : array_like, optional
        Frequency grid, rad/s (default: :func:`default_frequency_grid`).
    max_iter : int
        Maximum number of K-steps (the first uses D = I).
    real : {"complex-cover", "mixed"}
        ``"complex-cover"``: real blocks treated as complex throughout (D–K). ``"mixed"``:
        D–G–K — the ``"complex-cover"`` run K-step for K-step, then up to ``g_iter`` K-steps
        on the mixed-μ D–G scalings from its best iterate (module docs, step 3a); every
        iterate is judged by mixed μ and the best stable one returned, so the result's mixed
        μ is never above the complex-cover run's (on ``omega``). No real scalar blocks: the same.
    max_dscale_order : int
        Highest order tried for each D-scale fit.
    dscale_tol : float
        Order selection: the lowest common D-scale order whose fitted peak of σ̄(D_L N D_R⁻¹)
        (on a grid denser and a decade wider than ``omega``) is within ``(1 + dscale_tol)``
        of the peak with the data being fitted.
    relaxation : float
        Over-relaxation β ≥ 0 of the D-step: after an iteration that lowered the peak μ, the
        data fitted are ``d_k (d_k / d_{k−1})^β`` (β = 0: classical D–K; the best-iterate
        rule makes the occasional overshoot harmless).
    relaxation_slack : float
        β is halved (to β/8, then 0) until the extrapolated scalings keep the loop's scaled
        peak within ``(1 + relaxation_slack)`` of its complex-cover μ peak.
    patience : int
        Stop after this many iterations without improvement of the best peak μ.
    rel_improvement : float
        Relative decrease of the best peak μ that counts as an improvement.
    gamma_tol : float
        Relative tolerance of the γ bisection in the K-step.
    weight_power : float
        The D fits weight the log-magnitude error by ``(μ(ω)/max μ)^weight_power``.
    g_iter : int, optional
        D–G–K only: most K-steps of the D–G phase (default ``max_iter``; 0: the complex-cover iterates).
    g_cover : {"mobius", "affine"}
        D–G–K only, the real channels' cover in the D–G K-step (:mod:`ridecontrol.robust.dgk`):
        ``δ = (δ′ + τ)/(1 + τ δ′)`` (exact disc through ±1) or ``δ = c + R δ′`` (R over-bounding).
    g_candidates : int
        D–G–K only: D–G scalings tried by a K-step each iteration, lowest mixed μ kept (1: plain).
    lower_points : int
        Frequencies (of highest upper bound) where each iterate's lower bound is computed,
        all in one batch at the end; the best iterate gets the full curve.

    Returns
    -------
    MusynResult
        Best iterate and full history.

    Raises
    ------
    InputError
        Bad arguments or a plant the H∞ step cannot handle.
    UnstableSystemError
        If not a single iterate gave an internally stable closed loop.
    """
    t_start = time.perf_counter()
    problem = _problem(P, nmeas, ncon, blocks, omega, real, max_iter)
    settings = _Settings(max_iter=max_iter, max_dscale_order=max_dscale_order, dscale_tol=dscale_tol,
                         relaxation=relaxation, relaxation_slack=relaxation_slack, patience=patience,
                         rel_improvement=rel_improvement, gamma_tol=gamma_tol, weight_power=weight_power,
                         lower_points=lower_points, g_candidates=g_candidates,
                         g_iter=max_iter if g_iter is None else g_iter, g_cover=g_cover)
    return _run(problem, settings, t_start)


def _run(problem: _Problem, settings: _Settings, t_start: float) -> MusynResult:
    """Complex-cover D–K from D = I, then (D–G–K) the D–G iterations, then the lower bounds of every iterate.

    The complex-cover phase is the ``real="complex-cover"`` iteration step for step (same
    K-steps, same stopping rule on the complex-cover peak), so with ``real="mixed"`` its
    iterates include every iterate of the complex-cover run with the same settings; the
    D–G phase starts from the best of them by mixed μ and the best stable iterate of both
    phases is returned.
    """
    _check_settings(settings)
    search = _Search(candidates=[_DStep(fits=tuple(_identity_fit() for _ in range(problem.blk.shape[0])),
                                        predicted=_FIRST_GAMMA)],
                     steps=settings.max_iter + (settings.g_iter if problem.use_g else 0))
    complex_phase = replace(problem, use_g=False)
    it = _run_phase(complex_phase, settings, search, 0, settings.max_iter, by_complex=True)
    if problem.use_g and search.best is not None and settings.g_iter > 0:
        search.stale, search.stale_ref = 0, search.best["mu"]
        search.candidates = _next_candidates(problem, settings, search, search.best["trial"])
        _run_phase(problem, settings, search, it, settings.g_iter, by_complex=False)
    if search.best is None:
        raise UnstableSystemError("no D-K iterate gave an internally stable closed loop")
    structure = problem.blk if problem.evaluate_mixed else problem.cover
    return _final_result(search.best, search.history, search.near_peak, problem.grid, structure, t_start)


def _problem(P: control.StateSpace, nmeas: int, ncon: int, blocks: Sequence[Sequence[int]],
             omega: np.ndarray | None, real: str, max_iter: int) -> _Problem:
    """Validate the problem and derive what every iteration needs."""
    blk = _block_pairs(blocks)
    grid = default_frequency_grid(P) if omega is None else np.asarray(omega, dtype=float).ravel()
    _check_inputs(P, nmeas, ncon, blk, real, max_iter, grid)
    rows, cols = _block_dims(blk)
    evaluate_mixed = real == "mixed" and bool(np.any(blk[:, 0] < 0))
    return _Problem(P=P, nmeas=nmeas, ncon=ncon, grid=grid, dense=_check_grid(grid), blk=blk,
                    cover=_complex_cover(blk), rows=rows, cols=cols, evaluate_mixed=evaluate_mixed,
                    use_g=evaluate_mixed and bool(np.any(blk[:, 0] == -1)))


def _check_settings(settings: _Settings) -> None:
    """The settings :func:`_check_inputs` does not cover."""
    if settings.relaxation < 0:
        raise InputError("relaxation", f"must be >= 0, got {settings.relaxation}")
    if settings.lower_points < 1:
        raise InputError("lower_points", f"must be >= 1, got {settings.lower_points}")
    if settings.g_candidates < 1:
        raise InputError("g_candidates", f"must be >= 1, got {settings.g_candidates}")
    if settings.g_cover not in _G_COVERS:
        raise InputError("g_cover", f"must be one of {tuple(_G_COVERS)}, got {settings.g_cover!r}")
    if settings.g_iter < 0:
        raise InputError("g_iter", f"must be >= 0, got {settings.g_iter}")


def _run_phase(problem: _Problem, settings: _Settings, search: _Search, start: int, count: int,
               by_complex: bool) -> int:
    """Up to ``count`` K-steps numbered from ``start + 1``; returns the number of the last one run.

    ``by_complex``: the stopping rule (``patience``) counts improvements of the complex-cover
    peak (the D–K phase) rather than of the evaluation structure's peak (the D–G phase).
    """
    it = start
    for k in range(count):
        it = start + k + 1
        if not _iteration(problem, settings, search, it, more=k + 1 < count, by_complex=by_complex):
            break
    return it


@dataclass
class _Search:
    """What the iteration carries from one K-step to the next."""

    candidates: list[_DStep]                 # scalings the next K-step is run on
    history: list[MusynIteration] = field(default_factory=list)
    near_peak: list[np.ndarray] = field(default_factory=list)  # N(jω) where each iterate's upper bound is highest
    best: dict | None = None                 # best internally stable iterate so far (evaluation structure)
    stale_ref: float = np.inf                # best stable peak of the measure the stopping rule uses
    previous_d: np.ndarray | None = None     # D scales of the previous iterate (over-relaxation)
    last_mu_c: float = np.inf                # complex-cover peak of the previous iterate
    warm: tuple = (None, None, None)         # mussv warm starts: complex cover, mixed, D–G
    stale: int = 0                           # iterations without improvement
    steps: int = 0                           # most K-steps of the run (both phases), for the progress record


def _iteration(problem: _Problem, settings: _Settings, search: _Search, it: int, *, more: bool,
               by_complex: bool) -> bool:
    """One K-step, its analysis and the next D-step; False when the phase should stop.

    ``more``: another K-step of this phase may follow (so the next scalings are needed);
    ``by_complex``: see :func:`_run_phase`.
    """
    t0 = time.perf_counter()
    try:
        trial = _best_k_step(problem, search.candidates, it, settings.gamma_tol, search.warm)
    except (UnstableSystemError, InputError) as err:
        if it == 1:
            raise
        logger.info("iteration %d: K-step failed (%s); stopping", it, err)
        return False
    search.warm = trial.ana.warm
    _keep_best(search, trial, it, settings, by_complex)
    if more and search.stale < settings.patience:
        search.candidates = _next_candidates(problem, settings, search, trial)
    record = MusynIteration(
        iteration=it, gamma=trial.hres.gamma, mu_upper=float(trial.ana.upper.max()), mu_lower=float("nan"),
        mu_upper_complex=float(trial.ana.upper_complex.max()), controller_order=trial.hres.K.nstates,
        dscale_orders=tuple(f.order for f in trial.step.fits),
        spectral_abscissa=trial.alpha, stable=trial.alpha < 0.0, wall_time=time.perf_counter() - t0,
        g_scaled=trial.step.transform is not None)
    search.history.append(record)
    logger.info("iteration %d: gamma=%.4f mu upper=%.4f order=%d%s %s %.2fs", it, record.gamma, record.mu_upper,
                record.controller_order, " D-G" if record.g_scaled else "",
                "stable" if record.stable else "UNSTABLE", record.wall_time)
    log_progress(logger, "D-K iteration", it, search.steps)
    return search.stale < settings.patience


def _keep_best(search: _Search, trial: _Trial, it: int, settings: _Settings, by_complex: bool) -> None:
    """Remember the iterate if it is the best stable one (evaluation structure); count
    iterations without improvement of the stopping rule's measure (see :func:`_run_phase`)."""
    stable = trial.alpha < 0.0
    mu_peak = float(trial.ana.upper.max())
    # Lower bounds are computed for all iterates at once at the end, where the upper is highest.
    search.near_peak.append(trial.N_omega[np.argsort(trial.ana.upper)[-settings.lower_points:]])
    best = search.best
    if stable and (best is None or mu_peak < best["mu"]):
        search.best = {"iteration": it, "mu": mu_peak, "K": trial.hres.K, "N": trial.N, "fits": trial.step.fits,
                       "upper": trial.ana.upper, "trial": trial}
    measure = float(trial.ana.upper_complex.max()) if by_complex else mu_peak
    improved = stable and measure < search.stale_ref * (1.0 - settings.rel_improvement)
    if stable:
        search.stale_ref = min(search.stale_ref, measure)
    search.stale = 0 if improved else search.stale + 1


def _next_candidates(problem: _Problem, settings: _Settings, search: _Search, trial: _Trial) -> list[_DStep]:
    """D-step (and, with real blocks kept real, D–G steps) from the current iterate's analysis."""
    ana, N_omega = trial.ana, trial.N_omega
    mu_c = float(ana.upper_complex.max())
    target = _relaxed_target(ana.dscales, search.previous_d, settings.relaxation if mu_c < search.last_mu_c else 0.0,
                             N_omega, problem.grid, problem.rows, problem.cols, mu_c, settings.relaxation_slack)
    search.last_mu_c = mu_c
    search.previous_d = ana.dscales
    N_dense = freqresp(trial.N, problem.dense)
    fits, predicted = _select_block_scales(problem.grid, target, ana.upper_complex, N_omega, problem.dense, N_dense,
                                           problem.rows, problem.cols, settings.max_dscale_order,
                                           settings.dscale_tol, settings.weight_power)
    if not problem.use_g:
        return [_DStep(fits=fits, predicted=predicted)]
    steps = _dgk_steps(ana, N_omega, N_dense, problem, settings, search.warm[2])
    search.warm = search.warm[:2] + (steps[0].warm,)
    candidates = steps[:settings.g_candidates]
    logger.info("D-G step at level %.4f: current K reaches %s on the next scaled plants (complex-cover D step "
                "alone: %.4f)", steps[0].transform.beta, ", ".join(f"{c.predicted:.4f}" for c in candidates),
                predicted)
    return candidates


def _final_result(best: dict, history: list[MusynIteration], near_peak: list[np.ndarray], grid: np.ndarray,
                  structure: np.ndarray, t_start: float) -> MusynResult:
    """Lower bounds of every iterate and full curves of the best one, in one batched mussv call.

    Any achieved lower bound at any frequency is a lower bound of the peak, so an
    iterate's lower bound computed at its few frequencies of highest upper bound is a
    valid peak lower bound at a fraction of the cost of the whole grid.
    """
    k = grid.size
    stack = np.concatenate([freqresp(best["N"], grid)] + near_peak, axis=0)
    res = _mussv(stack, structure, None, lower=True)
    lower_all = np.asarray(res.lower, dtype=float)
    lower = lower_all[:k]
    upper = np.minimum(np.asarray(res.upper, dtype=float)[:k], best["upper"])
    offsets = np.cumsum([k] + [a.shape[0] for a in near_peak])
    history = [replace(h, mu_lower=float(np.max(lower_all[offsets[i]:offsets[i + 1]])))
               for i, h in enumerate(history)]
    rec = history[best["iteration"] - 1]
    rec = replace(rec, mu_lower=max(rec.mu_lower, float(lower.max())))
    history[best["iteration"] - 1] = rec
    return MusynResult(K=best["K"], mu=rec.mu_upper, mu_lower=rec.mu_lower,
                       gamma=rec.gamma, best_iteration=rec.iteration, history=tuple(history),
                       closed_loop=best["N"], omega=grid, mu_upper_curve=upper, mu_lower_curve=lower,
                       dscales=best["fits"], wall_time=time.perf_counter() - t_start)
