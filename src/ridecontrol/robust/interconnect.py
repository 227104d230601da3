"""Generic interconnections of a plant and a controller ``u = K y`` (positive feedback).

Everything is a :class:`control.StateSpace` combined by python-control itself
(``lft``, ``append``, ``series``, ``feedback``); only grid evaluations of large
systems go through the fast path :func:`ridecontrol.robust.freqresp.freqresp`.
Nothing here knows about the WPC design (that is :mod:`ridecontrol.robust.design`).
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from ..errors import InputError, UnstableSystemError
from ..model.dofs import CONTROL_INPUTS, MOTIONS, WAVE_INPUTS
from ..model.coefficients import HeavePitchCoefficients
from ..model.statespace import vessel_statespace
from ..uncertainty.lft import UncertainPlant
from .freqresp import freqresp

__all__ = ["VertexCheck", "closed_loop", "closed_loop_matrix", "closed_loop_rms", "identity", "reduce_controller",
           "scale_plant", "spectral_abscissa", "vertex_check"]

#: Condition number of ``I − D22 Dk`` above which a loop counts as ill-posed.
_ILL_POSED_CONDITION: float = 1e12


def identity(n: int) -> control.StateSpace:
    """Static ``n × n`` identity (no states), a pass-through channel of an ``append``.

    Parameters
    ----------
    n : int
        Number of inputs and outputs.

    Returns
    -------
    control.StateSpace
        ``y = u``.
    """
    return control.StateSpace(np.zeros((0, 0)), np.zeros((0, n)), np.zeros((n, 0)), np.eye(n))


def closed_loop(P: control.StateSpace, K: control.StateSpace, nmeas: int, ncon: int) -> control.StateSpace:
    """Lower LFT ``F_l(P, K)`` with ``u = K y`` (positive feedback), by :meth:`control.StateSpace.lft`.

    The closed-loop state is ``[x_P, x_K]``.

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant with inputs ``[w, u]`` and outputs ``[z, y]``.
    K : control.StateSpace
        Controller from ``y`` (``nmeas``) to ``u`` (``ncon``).
    nmeas, ncon : int
        Number of measurements and of control inputs.

    Returns
    -------
    control.StateSpace
        Closed loop from ``w`` to ``z``.

    Raises
    ------
    UnstableSystemError
        If the loop is ill-posed (``I − D22 Dk`` numerically singular).
    """
    d22 = np.asarray(P.D, dtype=float)[P.noutputs - nmeas:, P.ninputs - ncon:]
    dk = np.asarray(K.D, dtype=float).reshape(ncon, nmeas)
    if np.linalg.cond(np.eye(nmeas) - d22 @ dk) > _ILL_POSED_CONDITION:
        raise UnstableSystemError("closed loop is ill-posed: I - D22 Dk is singular")
    try:
        return P.lft(K, ncon, nmeas)
    except ValueError:
        # python-control's well-posedness test is a rank test relative to the largest entry, which a
        # controller in physical units (a PD with D ~ 1e8 N/m) trips although the loop is well posed
        # (checked above). Rescaling u by S leaves F_l unchanged: F_l(P·diag(I, S), S⁻¹K) = F_l(P, K).
        P_scaled, K_scaled = _rescale_control(P, K, ncon)
        return P_scaled.lft(K_scaled, ncon, nmeas)


def _rescale_control(P: control.StateSpace, K: control.StateSpace,
                     ncon: int) -> tuple[control.StateSpace, control.StateSpace]:
    """``P·diag(I, S)`` and ``S⁻¹K`` with ``S`` the size of each row of K's feed-through (≥ 1)."""
    s = np.maximum(np.abs(np.asarray(K.D, dtype=float)).max(axis=1, initial=0.0), 1.0)
    right = np.ones(P.ninputs)
    right[P.ninputs - ncon:] = s
    P_scaled = control.ss(P.A, P.B * right, P.C, P.D * right, inputs=P.input_labels, outputs=P.output_labels)
    K_scaled = control.ss(K.A, K.B, K.C / s[:, None], K.D / s[:, None],
                          inputs=K.input_labels, outputs=K.output_labels)
    return P_scaled, K_scaled


def spectral_abscissa(a: np.ndarray) -> float:
    """Largest real part of the eigenvalues of a state matrix (−inf without states).

    Parameters
    ----------
    a : ndarray
        Square state matrix.

    Returns
    -------
    float
        ``max Re λ(a)``; negative means asymptotically stable.
    """
    a = np.asarray(a, dtype=float)
    return float(np.max(np.linalg.eigvals(a).real)) if a.size else float("-inf")


def scale_plant(P: control.StateSpace, left: control.StateSpace, right_inverse: control.StateSpace,
                nmeas: int, ncon: int) -> control.StateSpace:
    """D-scaled generalised plant ``diag(D_L, I) · P · diag(D_R⁻¹, I)``.

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant, inputs ``[w, u]``, outputs ``[z, y]``.
    left : control.StateSpace
        ``D_L(s)``, square of size ``len(z)``.
    right_inverse : control.StateSpace
        ``D_R(s)⁻¹``, square of size ``len(w)``.
    nmeas, ncon : int
        Numbers of measurements and control inputs (left unscaled).

    Returns
    -------
    control.StateSpace
        Scaled plant with states ``[x_{D_R⁻¹}, x_P, x_{D_L}]``.
    """
    nw, nz = P.ninputs - ncon, P.noutputs - nmeas
    if left.ninputs != nz or left.noutputs != nz:
        raise InputError("left", f"must be {nz}x{nz}, got {left.noutputs}x{left.ninputs}")
    if right_inverse.ninputs != nw or right_inverse.noutputs != nw:
        raise InputError("right_inverse", f"must be {nw}x{nw}, got {right_inverse.noutputs}x{right_inverse.ninputs}")
    pre = control.append(right_inverse, identity(ncon))
    post = control.append(left, identity(nmeas))
    return control.series(pre, P, post)


def closed_loop_matrix(a_p: np.ndarray, b_u: np.ndarray, c_y: np.ndarray, K: control.StateSpace) -> np.ndarray:
    """State matrix of the plant ``(a_p, b_u, c_y)`` closed with ``u = K y``.

    Parameters
    ----------
    a_p, b_u, c_y : ndarray
        Plant state matrix, control input matrix, measurement matrix (no feed-through).
    K : control.StateSpace
        Controller.

    Returns
    -------
    ndarray
        ``[[A + B Dk C, B Ck], [Bk C, Ak]]`` (python-control's positive ``feedback``).
    """
    plant = control.ss(a_p, b_u, c_y, np.zeros((np.shape(c_y)[0], np.shape(b_u)[1])))
    return np.asarray(control.feedback(plant, K, sign=1).A, dtype=float)


def closed_loop_rms(coefficients: HeavePitchCoefficients, K: control.StateSpace, encounter_omega: np.ndarray,
                    motion_density: np.ndarray) -> dict[str, np.ndarray]:
    """Linear prediction of RMS motion and demand with the loop ``u = K y`` closed.

    The wave-induced motion enters as an output disturbance (paper eq. 7), so the
    controlled motion is ``S d`` with ``S = (I − G K)⁻¹`` and the demand ``K S d``,
    evaluated at ``s = −iω_e`` (Capytaine's ``e^{−iωt}`` convention of ``d``).

    Parameters
    ----------
    coefficients : HeavePitchCoefficients
        Plant model ``G`` (constant coefficients).
    K : control.StateSpace
        Controller in physical units.
    encounter_omega : ndarray, shape (n,)
        Ascending encounter frequencies [rad/s].
    motion_density : ndarray, shape (n, 2) or (n, 2, m)
        Complex wave-induced [heave, pitch] per √(rad/s): e.g. ``RAO(ω) √S_e(ω_e)``
        (coherent heave and pitch, shape (n, 2)), or ``m`` independent components.

    Returns
    -------
    dict
        ``open`` and ``closed`` RMS [m, rad] (shape (2,)), their ``ratio``, and the RMS
        ``demand`` [N, N m].
    """
    w = np.asarray(encounter_omega, dtype=float)
    d = np.asarray(motion_density, dtype=complex)
    if d.ndim == 2:
        d = d[:, :, None]
    G = vessel_statespace(coefficients)[list(MOTIONS), list(CONTROL_INPUTS)]
    # Real-coefficient systems: H(−iω) = conj(H(iω)). The fast path: tuning evaluates this thousands of times.
    g = np.conj(freqresp(G, w))
    k = np.conj(freqresp(K, w))
    closed = np.linalg.inv(np.eye(2)[None] - g @ k) @ d
    open_rms, closed_rms = _rms(d, w), _rms(closed, w)
    return {"open": open_rms, "closed": closed_rms, "ratio": closed_rms / open_rms, "demand": _rms(k @ closed, w)}


def _rms(x: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """RMS of each channel of a density ``x (n, channels, components)`` over ``omega``."""
    return np.sqrt(np.trapezoid(np.sum(np.abs(x) ** 2, axis=-1), omega, axis=0))


def reduce_controller(K: control.StateSpace, omega: np.ndarray, tol: float = 5e-3) -> control.StateSpace:
    """Balanced truncation of a stable controller to the lowest order within ``tol``.

    D–K controllers carry the states of the D-scale fits, many of them nearly
    cancelling (e.g. very slow pole/zero pairs); truncating them gives the simulator a
    small, well-conditioned controller. Orders are tried upwards and the first whose
    error ``max_ω σ̄(K − K_r) ≤ tol · max_ω σ̄(K)`` on ``omega`` is returned; an unstable
    ``K`` (balanced truncation needs a stable one) is returned unchanged.

    Parameters
    ----------
    K : control.StateSpace
        Controller (scaled units are best conditioned).
    omega : ndarray
        Frequencies [rad/s] of the error check.
    tol : float
        Relative error allowed.

    Returns
    -------
    control.StateSpace
        The reduced (or the original) controller.
    """
    if K.nstates == 0 or spectral_abscissa(K.A) >= 0:
        return K
    k_full = freqresp(K, omega)
    scale = float(np.linalg.svd(k_full, compute_uv=False).max())
    for order in range(2, K.nstates):
        try:
            k_red = control.balred(K, order, method="truncate")
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return K
        err = float(np.linalg.svd(k_full - freqresp(k_red, omega), compute_uv=False).max())
        if err <= tol * scale:
            return k_red
    return K


@dataclass(frozen=True)
class VertexCheck:
    """Closed-loop stability at every vertex of the parameter box.

    Parameters
    ----------
    vertices : ndarray, shape (256, 8)
        δ at each vertex.
    spectral_abscissa : ndarray, shape (256,)
        Largest real part of the closed-loop poles at each vertex [1/s].
    """

    vertices: np.ndarray
    spectral_abscissa: np.ndarray

    @property
    def all_stable(self) -> bool:
        """Whether every vertex closed loop is asymptotically stable."""
        return bool(np.all(self.spectral_abscissa < 0.0))

    @property
    def n_unstable(self) -> int:
        """Number of vertices with an unstable closed loop."""
        return int(np.sum(self.spectral_abscissa >= 0.0))

    @property
    def worst(self) -> float:
        """Largest spectral abscissa over the vertices [1/s]."""
        return float(self.spectral_abscissa.max())


def vertex_check(plant: UncertainPlant, K: control.StateSpace) -> VertexCheck:
    """Close the loop ``u = K y`` on the perturbed model at every vertex of the box.

    Parameters
    ----------
    plant : UncertainPlant
        LFT of the uncertain model (physical units).
    K : control.StateSpace
        Controller [heave, pitch] → [F_u, M_u] in physical units.

    Returns
    -------
    VertexCheck
        Spectral abscissa of each vertex closed loop.
    """
    vertices = plant.box.vertices()
    abscissa = np.empty(len(vertices))
    for i, delta in enumerate(vertices):
        perturbed = control.ss(*plant.close(delta), inputs=list(WAVE_INPUTS + CONTROL_INPUTS),
                               outputs=list(MOTIONS))[list(MOTIONS), list(CONTROL_INPUTS)]
        abscissa[i] = spectral_abscissa(closed_loop_matrix(perturbed.A, perturbed.B, perturbed.C, K))
    return VertexCheck(vertices=vertices, spectral_abscissa=abscissa)
