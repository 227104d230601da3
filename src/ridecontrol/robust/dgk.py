"""The G-step of D–G–K μ-synthesis: real parameters as real in the K-step.

Why a disc
----------
For a real scalar block ``δ ∈ [−1, 1]`` the Fan–Tits–Doyle certificate of the
upper bound of :mod:`ridecontrol.robust.mu` at level β, in its scaled coordinates
``A = T M T⁻¹/β`` and ``g = Ĝ_ii/β``, says exactly that ``I − A Δ`` stays
invertible for every ``δ`` in the complex disc with centre ``j g`` and radius
``√(1 + g²)`` — a disc through ±1, i.e. a tighter cover of the interval than the
unit disc of the complex cover (``g = 0``). Substituting ``δ = c + r δ'`` with
``|δ'| ≤ 1`` turns the mixed problem into a complex one (Young 1996, *Controller
design with real parametric uncertainty*, Int. J. Control 65(3), 469–509, where the
same D–G scalings are absorbed into the K-step; the MATLAB ``musyn`` documentation
describes the same D–G–K loop)::

    N' = R (I − (N/β) C)⁻¹ (N/β),   C = diag(c_i) on the real channels, R = diag(r_i).

Any disc that contains ``[−1, 1]`` gives a valid cover, so the centre ``c_i(s)`` may
be **any** stable real-rational function: it is fitted to ``j g_i(ω)`` by linear least
squares over fixed real poles, and the radius is then the exact
``r_i(ω) = max |1 ± c_i(jω)|`` of that fit, realised by a stable minimum-phase
``R_i(s)`` raised until ``|R_i(jω)| ≥ r_i(ω)`` on a dense check grid. With ``C(s)`` and
``R(s)`` in the loop (:func:`transformed_plant`) the K-step's scaled plant is an
ordinary complex-μ problem whose H∞ norm < 1 certifies mixed μ(N) < β at every
frequency of the check grid; every iterate is re-analysed by the true mixed μ anyway.

Repeated real blocks (``[-k, 0]``, k > 1) keep the unit disc (``c = 0``, ``r = 1``).

The Möbius cover (the default of ``musyn``)
-------------------------------------------
``δ = (δ′ + τ)/(1 + τ δ′)`` with a stable real-rational ``τ(s)``, ``|τ| < 1``, maps the unit
disc **exactly** onto the disc through ±1 of height ``g = tan(2 Im artanh τ)``
(:func:`disc_height`): in ``w = artanh δ`` it is a translation, so ``Re τ`` costs nothing
and there is no radius to over-bound (:func:`mobius_transform`, :func:`mobius_response`,
:func:`mobius_plant`). The affine change above (:func:`g_transform`) is kept as
``musyn(..., g_cover="affine")``.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .dfit import DScaleFit, fit_dscale
from .interconnect import closed_loop, identity, scale_plant
from .mu import BlockStructure, MuResult

__all__ = ["CentreFit", "GTransform", "MobiusTransform", "disc_centres", "disc_height", "fit_centres",
           "g_transform", "mobius_plant", "mobius_response", "mobius_transform", "transform_response",
           "transformed_plant"]

#: Number of fixed real poles of each centre fit (log-spaced over the band where μ is near its peak).
CENTRE_POLES: int = 3
#: Certified centre heights are clipped to ±G_MAX (a larger |g| means the block hardly matters).
G_MAX: float = 2.0
#: Weight of "centre 0" (the complex cover) relative to the peak weight, at every frequency.
_ZERO_WEIGHT = 0.05
#: Ridge weight on the centre coefficients (relative to the weighted basis energy).
_RIDGE = 1e-2
#: Extra weight of the real part of the centre error: Re c inflates the disc (r² = 1 + |c|² + 2|Re c|),
#: a wrong Im c only moves it.
REAL_PART_WEIGHT: float = 1.0


def scalar_real_blocks(structure: BlockStructure) -> tuple:
    """The 1×1 real blocks of ``structure`` (the ones the G-step treats).

    Parameters
    ----------
    structure : BlockStructure
        Parsed block structure.

    Returns
    -------
    tuple of Block
        Real scalar blocks in structure order.
    """
    return tuple(b for b in structure.real_blocks if b.rows == 1)


def disc_centres(result: MuResult, beta: float) -> np.ndarray:
    """Imaginary parts ``g_i(ω)`` of the certified disc centres ``j g_i`` at level β.

    Parameters
    ----------
    result : MuResult
        Mixed-μ upper bounds (``mussv``) of a stack of matrices, shape (k, n, m).
    beta : float
        Common level, at least every ``result.upper`` (the certificate at level
        β(ω) holds at any larger level).

    Returns
    -------
    numpy.ndarray, shape (k, n_real)
        ``g_i = Ĝ_ii / β`` per frequency and real scalar block.
    """
    # result.G is scale-free (the certificate of M/μ̄ at each frequency), so Ĝ = G μ̄ whatever
    # scale mussv solved the problem at.
    G = np.asarray(result.G) * np.asarray(result.upper)[:, None, None]
    cols = [G[:, b.col_start, b.row_start].real for b in scalar_real_blocks(result.structure)]
    return np.stack(cols, axis=1) / beta


@dataclass(frozen=True)
class CentreFit:
    """Stable real-rational disc centres ``c_i(s) = θ_i0 + Σ_k θ_ik a_k/(s + a_k)``.

    Parameters
    ----------
    poles : numpy.ndarray, shape (p,)
        Pole magnitudes ``a_k > 0``, rad/s.
    coef : numpy.ndarray, shape (n_real, p + 1)
        Real coefficients, constant term first.
    """

    poles: np.ndarray
    coef: np.ndarray

    def response(self, omega: np.ndarray) -> np.ndarray:
        """``c_i(jω)`` for every frequency and block, shape (k, n_real).

        Parameters
        ----------
        omega : numpy.ndarray
            Frequencies, rad/s.

        Returns
        -------
        numpy.ndarray
            Complex centres.
        """
        return _basis(np.asarray(omega, dtype=float), self.poles) @ self.coef.T

    def block_system(self, i: int) -> control.StateSpace:
        """SISO ``c_i(s)`` in state space (one state per pole).

        Parameters
        ----------
        i : int
            Index of the real scalar block.

        Returns
        -------
        control.StateSpace
            The centre of block ``i``.
        """
        a = self.poles
        return control.ss(-np.diag(a), a[:, None], self.coef[i, 1:][None, :], [[self.coef[i, 0]]])


def _basis(omega: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """Columns ``1, a_k/(jω + a_k)``, shape (k, p + 1)."""
    s = 1j * omega[:, None]
    return np.hstack([np.ones((omega.size, 1)), poles[None, :] / (s + poles[None, :])])


def centre_poles(omega: np.ndarray, mu_curve: np.ndarray, count: int = CENTRE_POLES,
                 level: float = 0.8) -> np.ndarray:
    """Log-spaced pole magnitudes over the band where μ ≥ ``level`` × its peak (at least a decade).

    Parameters
    ----------
    omega : numpy.ndarray
        Frequencies, rad/s.
    mu_curve : numpy.ndarray
        μ upper bound at each frequency.
    count : int
        Number of poles.
    level : float
        Fraction of the peak that defines the band.

    Returns
    -------
    numpy.ndarray
        Pole magnitudes, rad/s.
    """
    near = omega[mu_curve >= level * mu_curve.max()]
    lo, hi = np.log10(near.min()), np.log10(near.max())
    mid = 0.5 * (lo + hi)
    half = max(0.5 * (hi - lo), 0.5)
    return np.logspace(mid - half, mid + half, count)


def fit_centres(omega: np.ndarray, g: np.ndarray, weight: np.ndarray, poles: np.ndarray, *,
                real_part_weight: float = REAL_PART_WEIGHT, clip: float = G_MAX) -> CentreFit:
    """Least-squares fit of ``c_i(jω) ≈ j g_i(ω)`` with fixed real poles.

    Besides the weighted data error, every frequency pulls the centre towards 0 (the
    complex cover) with weight ``_ZERO_WEIGHT``, since a centre far from both ``j g``
    and 0 inflates the disc there.

    Parameters
    ----------
    omega : numpy.ndarray, shape (k,)
        Frequencies, rad/s.
    g : numpy.ndarray, shape (k, n_real)
        Certified centre heights (:func:`disc_centres`).
    weight : numpy.ndarray, shape (k,)
        Non-negative weights of the squared error (e.g. the μ curve to a power).
    poles : numpy.ndarray
        Pole magnitudes, rad/s (:func:`centre_poles`).
    real_part_weight : float
        Weight of the real part of the error relative to the imaginary part.
    clip : float
        The targets ``g`` are clipped to ``±clip``.

    Returns
    -------
    CentreFit
        Real coefficients per block.
    """
    poles = np.asarray(poles, dtype=float)
    basis = _basis(omega, poles)
    Phi = basis * np.sqrt(weight)[:, None]
    Z = basis * np.sqrt(_ZERO_WEIGHT)
    A = np.vstack([real_part_weight * Phi.real, Phi.imag, Z.real, Z.imag])
    ridge = _RIDGE * max(float(np.sum(np.abs(Phi) ** 2)) / Phi.shape[1], 1e-300)
    lhs = A.T @ A + ridge * np.eye(A.shape[1])
    zeros = np.zeros(2 * omega.size)
    coef = np.empty((g.shape[1], poles.size + 1))
    for i in range(g.shape[1]):
        target = 1j * np.clip(g[:, i], -clip, clip) * np.sqrt(weight)
        coef[i] = np.linalg.solve(lhs, A.T @ np.concatenate([real_part_weight * target.real, target.imag, zeros]))
    return CentreFit(poles=poles, coef=coef)


def disc_radius(c: np.ndarray) -> np.ndarray:
    """Smallest radius of a disc with centre ``c`` that contains ``[−1, 1]``: ``max |1 ± c|``.

    Parameters
    ----------
    c : numpy.ndarray
        Complex centres.

    Returns
    -------
    numpy.ndarray
        Radii (≥ 1, same shape).
    """
    return np.maximum(np.abs(1.0 - c), np.abs(1.0 + c))


def _upper_radius_fit(dense: np.ndarray, r: np.ndarray, weight: np.ndarray, max_order: int) -> DScaleFit:
    """Stable minimum-phase ``R(s)`` with ``|R(jω)| ≥ r(ω)`` on ``dense``.

    Each order up to ``max_order`` is fitted (log error weighted by ``weight``) and
    raised by its largest shortfall anywhere on ``dense``; the one with the smallest
    weighted mean log excess over ``r`` is returned.
    """
    best: tuple[float, DScaleFit] | None = None
    for order in range(max_order + 1):
        fit = fit_dscale(dense, r, order=order, weight=weight)
        factor = max(float(np.max(r / fit.magnitude(dense))), 1.0)
        raised = DScaleFit(order=fit.order, error=fit.error, gain=fit.gain * factor, zeros=fit.zeros,
                           poles=fit.poles)
        excess = float(np.average(np.log(raised.magnitude(dense) / r), weights=weight))
        if best is None or excess < best[0]:
            best = (excess, raised)
    return best[1]


@dataclass(frozen=True)
class GTransform:
    """The loop change ``δ = c + r δ'`` of the real scalar blocks at level β.

    Parameters
    ----------
    structure : BlockStructure
        The true (mixed) structure.
    beta : float
        Level the Δ channels are normalised by.
    centres : CentreFit
        ``c_i(s)``.
    radii : tuple of DScaleFit
        ``R_i(s)``, one per real scalar block, ``|R_i| ≥ max|1 ± c_i|``.
    """

    structure: BlockStructure
    beta: float
    centres: CentreFit
    radii: tuple[DScaleFit, ...]

    def response(self, N_omega: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """Transformed closed loop ``N'(jω)`` from ``N(jω)`` (see module docs).

        Parameters
        ----------
        N_omega : numpy.ndarray, shape (k, n, m)
            Closed-loop response (inputs ``w``, outputs ``z``, Δ is m×n).
        omega : numpy.ndarray, shape (k,)
            Frequencies, rad/s.

        Returns
        -------
        numpy.ndarray, shape (k, n, m)
            ``N'(jω)``, to be analysed with the complex cover of the structure.
        """
        r = np.stack([f.magnitude(omega) for f in self.radii], axis=1)
        return transform_response(N_omega, self.structure, self.beta, self.centres.response(omega), r)

    def plant(self, P: control.StateSpace, nmeas: int, ncon: int) -> control.StateSpace:
        """The generalised plant whose closed loop with any K is ``N′`` of that K (:func:`transformed_plant`).

        Parameters
        ----------
        P : control.StateSpace
            Generalised plant, inputs ``[w, u]``, outputs ``[z, y]``.
        nmeas, ncon : int
            Numbers of measurements and control inputs.

        Returns
        -------
        control.StateSpace
            Plant with inputs ``[v, u]`` and outputs ``[z′, y]``.
        """
        return transformed_plant(P, nmeas, ncon, self)


def transform_response(N_omega: np.ndarray, structure: BlockStructure, beta: float, c: np.ndarray,
                       r: np.ndarray) -> np.ndarray:
    """``R (I − (N/β) C)⁻¹ (N/β)`` at each frequency.

    Parameters
    ----------
    N_omega : numpy.ndarray, shape (k, n, m)
        Closed-loop response.
    structure : BlockStructure
        Block structure (the real scalar blocks get ``c`` and ``r``).
    beta : float
        Normalising level.
    c, r : numpy.ndarray, shape (k, n_real)
        Disc centres and radii per frequency and real scalar block.

    Returns
    -------
    numpy.ndarray, shape (k, n, m)
        Transformed response.
    """
    k, n, m = N_omega.shape
    A = N_omega / beta
    Cd = np.zeros((k, m, n), dtype=complex)
    rows = np.ones((k, n))
    for i, b in enumerate(scalar_real_blocks(structure)):
        Cd[:, b.row_start, b.col_start] = c[:, i]
        rows[:, b.col_start] = r[:, i]
    return rows[:, :, None] * np.linalg.solve(np.eye(n) - A @ Cd, A)


def transformed_plant(P: control.StateSpace, nmeas: int, ncon: int, transform: GTransform) -> control.StateSpace:
    """Generalised plant whose closed loop with any K is ``N'`` of that K.

    The ``[z_Δ, z]`` outputs are divided by β, the real channels closed through
    ``w_i = c_i(s) z_i/β + v_i`` and their outputs multiplied by ``R_i(s)``.

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant, inputs ``[w, u]``, outputs ``[z, y]``.
    nmeas, ncon : int
        Numbers of measurements and control inputs.
    transform : GTransform
        The loop change.

    Returns
    -------
    control.StateSpace
        Plant with inputs ``[v, u]`` and outputs ``[z', y]`` (same sizes as ``P``).
    """
    A, B, C, D = (np.asarray(M, dtype=float) for M in (P.A, P.B, P.C, P.D))
    nw, nz = B.shape[1] - ncon, C.shape[0] - nmeas
    C = C.copy()
    D = D.copy()
    C[:nz] /= transform.beta
    D[:nz] /= transform.beta
    # Q: inputs [v, u, u_c], outputs [z, y, y_c = z]; w = v + u_c and u_c = C(s) y_c closes the loop.
    Bq = np.hstack([B, B[:, :nw]])
    Cq = np.vstack([C, C[:nz]])
    Dq = np.vstack([np.hstack([D, D[:, :nw]]), np.hstack([D[:nz], D[:nz, :nw]])])
    closed = closed_loop(control.ss(A, Bq, Cq, Dq), _centre_system(transform, nz, nw), nz, nw)
    return scale_plant(closed, _radius_system(transform, nz), identity(nw), nmeas, ncon)


def _centre_system(transform: GTransform, nz: int, nw: int) -> control.StateSpace:
    """``C(s)`` from ``z`` (nz) to ``w`` (nw): ``c_i`` at (row_start_i, col_start_i)."""
    blocks = scalar_real_blocks(transform.structure)
    parts = [transform.centres.block_system(i) for i in range(len(blocks))]
    diag = control.append(*parts)
    B = np.zeros((diag.nstates, nz))
    Cm = np.zeros((nw, diag.nstates))
    Dm = np.zeros((nw, nz))
    Bd, Cd, Dd = (np.asarray(M, dtype=float) for M in (diag.B, diag.C, diag.D))
    for i, b in enumerate(blocks):
        B[:, b.col_start] = Bd[:, i]
        Cm[b.row_start] = Cd[i]
        Dm[b.row_start, b.col_start] = Dd[i, i]
    return control.StateSpace(np.asarray(diag.A, dtype=float).reshape(diag.nstates, diag.nstates), B, Cm, Dm)


def _radius_system(transform: GTransform, nz: int) -> control.StateSpace:
    """``diag(R_i(s))`` on the real channels' outputs, identity elsewhere."""
    blocks = {b.col_start: i for i, b in enumerate(scalar_real_blocks(transform.structure))}
    one = identity(1)
    return control.append(*(transform.radii[blocks[j]].system if j in blocks else one for j in range(nz)))


def g_transform(result: MuResult, mu_curve: np.ndarray, omega: np.ndarray, dense: np.ndarray, *,
                weight_power: float = 4.0, radius_order: int = 4, shrink: float = 1.0) -> GTransform:
    """Fit the loop change from a mixed-μ analysis of the current closed loop.

    Parameters
    ----------
    result : MuResult
        Mixed-μ upper bounds of ``N(jω)`` on ``omega`` (with their certificates).
    mu_curve : numpy.ndarray, shape (k,)
        The upper bound curve (``result.upper``); its peak is the level β.
    omega : numpy.ndarray, shape (k,)
        Frequencies of ``result``, rad/s.
    dense : numpy.ndarray
        Denser, wider grid on which ``|R_i| ≥ max|1 ± c_i|`` is enforced.
    weight_power : float
        The centre fit weights the squared error by ``(μ(ω)/β)^weight_power``.
    radius_order : int
        Highest order tried for each ``R_i`` fit.
    shrink : float
        Factor in (0, 1] on the fitted centres (towards the complex cover).

    Returns
    -------
    GTransform
        Centres, radii and level.
    """
    beta = float(np.max(mu_curve))
    g = disc_centres(result, beta)
    weight = (np.maximum(mu_curve, 0.0) / beta) ** weight_power
    fit = fit_centres(omega, g, weight, centre_poles(omega, mu_curve))
    centres = CentreFit(poles=fit.poles, coef=shrink * fit.coef)
    r_dense = disc_radius(centres.response(dense))
    mu_dense = np.interp(np.log(dense), np.log(omega), mu_curve / beta)
    w_dense = np.maximum(mu_dense, 0.0) ** weight_power + _ZERO_WEIGHT
    radii = tuple(_upper_radius_fit(dense, r_dense[:, i], w_dense, radius_order) for i in range(r_dense.shape[1]))
    return GTransform(structure=result.structure, beta=beta, centres=centres, radii=radii)


# --------------------------------------------------------------------------------------------
# The Möbius (LFT) cover: the disc exactly, from any stable real-rational τ(s) with |τ| < 1.
# --------------------------------------------------------------------------------------------

#: Relative gap ``1 − μ_mixed/μ_complex`` from which the certified height is fitted in full
#: (below it the target is scaled towards 0, which certifies ``μ_complex`` there).
GAP_FULL: float = 0.02
#: Largest |τ(jω)| allowed on the check grid (the map degenerates as |τ| → 1).
TAU_MAX: float = 0.95
#: Weight of the real part of the τ-fit error: Re τ leaves the disc unchanged to first order
#: (``Im artanh(x + j y) ≈ y/(1 − x²)``), it only moves δ′ within the disc.
TAU_REAL_PART_WEIGHT: float = 0.3


def disc_height(tau: np.ndarray) -> np.ndarray:
    """Height ``g`` of the centre ``j g`` of the disc ``δ = (δ′ + τ)/(1 + τ δ′)``, ``|δ′| ≤ 1``, maps onto.

    With ``δ = tanh w`` the map is ``w = artanh δ′ + artanh τ``; ``artanh`` takes the unit
    disc onto the strip ``|Im w| < π/4`` and ``[−1, 1]`` onto the real axis, so the image is
    the disc through ±1 whose strip is shifted by ``Im artanh τ``: ``g = tan(2 Im artanh τ)``.
    ``Re τ`` only slides δ′ along the strip (a disc automorphism fixing ±1).

    Parameters
    ----------
    tau : numpy.ndarray
        Complex values with ``|τ| < 1``.

    Returns
    -------
    numpy.ndarray
        Real heights ``g`` (same shape); ``τ = j tan(½ arctan g)`` gives height ``g``.
    """
    return np.tan(2.0 * np.arctanh(np.asarray(tau, dtype=complex)).imag)


def mobius_response(N_omega: np.ndarray, structure: BlockStructure, beta: float, tau: np.ndarray) -> np.ndarray:
    """``N′ = F (I − (N/β) C)⁻¹ (N/β) E + H`` for ``δ_i = (δ′_i + τ_i)/(1 + τ_i δ′_i)``.

    On each real scalar channel ``w_i = τ_i z_i + (1 − τ_i) v_i`` and
    ``q_i = (1 + τ_i) z_i − τ_i v_i``, so ``C = diag(τ)``, ``E = diag(1 − τ)``,
    ``F = diag(1 + τ)``, ``H = −diag(τ)`` there and ``0, I, I, 0`` on the other channels;
    ``v = Δ′ q`` closes the loop, and ``det(I − N′Δ′) = 0`` iff ``det(I − (N/β)Δ) = 0``.

    Parameters
    ----------
    N_omega : numpy.ndarray, shape (k, n, m)
        Closed-loop response.
    structure : BlockStructure
        Block structure (the real scalar blocks get ``τ``).
    beta : float
        Normalising level.
    tau : numpy.ndarray, shape (k, n_real)
        ``τ_i(jω)`` per frequency and real scalar block, ``|τ| < 1``.

    Returns
    -------
    numpy.ndarray, shape (k, n, m)
        Transformed response, to be analysed with the complex cover of the structure.
    """
    k, n, m = N_omega.shape
    A = N_omega / beta
    Cd = np.zeros((k, m, n), dtype=complex)
    E = np.ones((k, m), dtype=complex)
    F = np.ones((k, n), dtype=complex)
    H = np.zeros((k, n, m), dtype=complex)
    for i, b in enumerate(scalar_real_blocks(structure)):
        Cd[:, b.row_start, b.col_start] = tau[:, i]
        E[:, b.row_start] = 1.0 - tau[:, i]
        F[:, b.col_start] = 1.0 + tau[:, i]
        H[:, b.col_start, b.row_start] = -tau[:, i]
    core = np.linalg.solve(np.eye(n) - A @ Cd, A)
    return F[:, :, None] * core * E[:, None, :] + H


@dataclass(frozen=True)
class MobiusTransform:
    """The loop change ``δ_i = (δ′_i + τ_i(s))/(1 + τ_i(s) δ′_i)`` of the real scalar blocks at level β.

    Parameters
    ----------
    structure : BlockStructure
        The true (mixed) structure.
    beta : float
        Level the Δ channels are normalised by.
    taus : CentreFit
        ``τ_i(s)`` (stable, ``|τ_i(jω)| ≤`` :data:`TAU_MAX` on the check grid).
    """

    structure: BlockStructure
    beta: float
    taus: CentreFit

    def response(self, N_omega: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """Transformed closed loop ``N′(jω)`` from ``N(jω)`` (:func:`mobius_response`).

        Parameters
        ----------
        N_omega : numpy.ndarray, shape (k, n, m)
            Closed-loop response.
        omega : numpy.ndarray, shape (k,)
            Frequencies, rad/s.

        Returns
        -------
        numpy.ndarray, shape (k, n, m)
            ``N′(jω)``.
        """
        return mobius_response(N_omega, self.structure, self.beta, self.taus.response(omega))

    def plant(self, P: control.StateSpace, nmeas: int, ncon: int) -> control.StateSpace:
        """The generalised plant whose closed loop with any K is ``N′`` of that K (:func:`mobius_plant`).

        Parameters
        ----------
        P : control.StateSpace
            Generalised plant, inputs ``[w, u]``, outputs ``[z, y]``.
        nmeas, ncon : int
            Numbers of measurements and control inputs.

        Returns
        -------
        control.StateSpace
            Plant with inputs ``[v, u]`` and outputs ``[q, y]``.
        """
        return mobius_plant(P, nmeas, ncon, self)


def mobius_plant(P: control.StateSpace, nmeas: int, ncon: int, transform: MobiusTransform) -> control.StateSpace:
    """Generalised plant with the real channels closed through ``τ_i(s)`` (see :func:`mobius_response`).

    ``[z, y]`` with ``z`` divided by β; on each real channel ``e_i = τ_i(s)(z_i − v_i)``,
    ``w_i = v_i + e_i`` and ``q_i = z_i + e_i`` (the 2×2 map ``[[τ, 1 − τ], [1 + τ, −τ]]``
    is ``[[0, 1], [1, 0]] + [1; 1] τ [1, −1]``, so one realisation of ``τ_i`` suffices).

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant, inputs ``[w, u]``, outputs ``[z, y]``.
    nmeas, ncon : int
        Numbers of measurements and control inputs.
    transform : MobiusTransform
        The loop change.

    Returns
    -------
    control.StateSpace
        Plant with inputs ``[v, u]`` and outputs ``[q, y]`` (same sizes as ``P``).
    """
    A, B, C, D = (np.asarray(M, dtype=float) for M in (P.A, P.B, P.C, P.D))
    nw, nz = B.shape[1] - ncon, C.shape[0] - nmeas
    C, D = C.copy(), D.copy()
    C[:nz] /= transform.beta
    D[:nz] /= transform.beta
    blocks = scalar_real_blocks(transform.structure)
    nr = len(blocks)
    Sw = np.zeros((nw, nr))      # e into w
    Sz = np.zeros((nz, nr))      # e into q
    for i, b in enumerate(blocks):
        Sw[b.row_start, i] = 1.0
        Sz[b.col_start, i] = 1.0
    Pz, Pv = Sz.T, Sw.T          # pick z_i and v_i
    B1, D11, D21 = B[:, :nw], D[:nz, :nw], D[nz:, :nw]
    # Q: inputs [v, u, e], outputs [q, y, y_c = z_r − v_r]; then e = τ(s) y_c.
    Bq = np.hstack([B, B1 @ Sw])
    Cq = np.vstack([C, Pz @ C[:nz]])
    Dq = np.vstack([np.hstack([D[:nz], D11 @ Sw + Sz]),
                    np.hstack([D[nz:], D21 @ Sw]),
                    np.hstack([Pz @ D[:nz] - np.hstack([Pv, np.zeros((nr, ncon))]), Pz @ D11 @ Sw])])
    return closed_loop(control.ss(A, Bq, Cq, Dq), _tau_system(transform), nr, nr)


def _tau_system(transform: MobiusTransform) -> control.StateSpace:
    """``diag(τ_i(s))`` in state space."""
    parts = [transform.taus.block_system(i) for i in range(transform.taus.coef.shape[0])]
    return control.append(*parts)


def gain_band_poles(omega: np.ndarray, mu_curve: np.ndarray, complex_curve: np.ndarray,
                    count: int = CENTRE_POLES, level: float = 0.1) -> np.ndarray:
    """Log-spaced pole magnitudes over the band where treating the real blocks as real pays.

    The band is where the relative gap ``1 − μ_mixed/μ_complex`` is at least ``level`` ×
    its largest value (at least a decade wide); with no gap anywhere it falls back to
    :func:`centre_poles`. Poles far outside that band (e.g. where μ is flat at its peak
    over decades, as after complex D–K) only slow the loop down and ill-condition the K-step.

    Parameters
    ----------
    omega : numpy.ndarray
        Frequencies, rad/s.
    mu_curve, complex_curve : numpy.ndarray
        Mixed and complex-cover μ upper bounds at each frequency.
    count : int
        Number of poles.
    level : float
        Fraction of the largest gap that defines the band.

    Returns
    -------
    numpy.ndarray
        Pole magnitudes, rad/s.
    """
    gap = 1.0 - np.asarray(mu_curve) / np.maximum(np.asarray(complex_curve), 1e-300)
    if not np.max(gap) > 1e-3:
        return centre_poles(omega, mu_curve, count)
    return centre_poles(omega, np.maximum(gap, 0.0), count, level=level)


def mobius_transform(result: MuResult, mu_curve: np.ndarray, omega: np.ndarray, dense: np.ndarray, *,
                     weight_power: float = 4.0, shrink: float = 1.0,
                     complex_curve: np.ndarray | None = None) -> MobiusTransform:
    """Fit the Möbius loop change from a mixed-μ analysis of the current closed loop.

    The certified heights ``g_i(ω)`` (:func:`disc_centres`, clipped to ±:data:`G_MAX`)
    become targets ``τ_i(jω) ≈ j tan(½ arctan g_i)`` (the τ whose disc has height g),
    fitted by :func:`fit_centres` with the real part weighted by
    :data:`TAU_REAL_PART_WEIGHT`; each τ_i is then scaled down, if needed, so that
    ``|τ_i(jω)| ≤`` :data:`TAU_MAX` on ``dense``. Whatever the fit, each disc contains
    ``[−1, 1]`` exactly: there is no radius to over-bound.

    Parameters
    ----------
    result : MuResult
        Mixed-μ upper bounds of ``N(jω)`` on ``omega`` (with their certificates).
    mu_curve : numpy.ndarray, shape (k,)
        The upper bound curve; its peak is the level β.
    omega : numpy.ndarray, shape (k,)
        Frequencies of ``result``, rad/s.
    dense : numpy.ndarray
        Denser, wider grid on which ``|τ_i| ≤ TAU_MAX`` is enforced.
    weight_power : float
        The fit weights the squared error by ``(μ(ω)/β)^weight_power``.
    shrink : float
        Factor in (0, 1] on the fitted τ (towards the complex cover, τ = 0).
    complex_curve : numpy.ndarray, optional
        Complex-cover μ upper bounds on ``omega``: the poles of τ are then placed where
        the mixed bound is well below them (:func:`gain_band_poles`), else over the band
        where μ is near its peak (:func:`centre_poles`); and where the two bounds are
        within :data:`GAP_FULL` of each other the target height is scaled towards 0
        (g = 0 certifies the complex bound there, and a certified g is not unique
        where the real blocks do not matter).

    Returns
    -------
    MobiusTransform
        τ fits and level.
    """
    beta = float(np.max(mu_curve))
    g = np.clip(disc_centres(result, beta), -G_MAX, G_MAX)
    weight = (np.maximum(mu_curve, 0.0) / beta) ** weight_power
    if complex_curve is None:
        poles, share = centre_poles(omega, mu_curve), np.ones_like(weight)
    else:
        poles = gain_band_poles(omega, mu_curve, complex_curve)
        gap = 1.0 - np.asarray(mu_curve) / np.maximum(np.asarray(complex_curve), 1e-300)
        share = np.clip(gap / GAP_FULL, 0.0, 1.0)
    fit = fit_centres(omega, np.tan(0.5 * np.arctan(g)) * share[:, None], weight, poles,
                      real_part_weight=TAU_REAL_PART_WEIGHT, clip=np.inf)
    coef = shrink * fit.coef
    peak = np.max(np.abs(CentreFit(poles=fit.poles, coef=coef).response(dense)), axis=0)
    coef = coef * np.minimum(1.0, TAU_MAX / np.maximum(peak, 1e-300))[:, None]
    return MobiusTransform(structure=result.structure, beta=beta, taus=CentreFit(poles=fit.poles, coef=coef))
