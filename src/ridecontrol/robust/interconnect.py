"""Generic interconnections of a plant and a controller ``u = K y`` (positive feedback).

Everything is a :class:`control.StateSpace` combined by python-control itself
(``lft``, ``append``, ``series``, ``feedback``); only grid evaluations of large
systems go through the fast path :func:`ridecontrol.robust.freqresp.freqresp`.
Nothing here knows about the WPC design (that is :mod:`ridecontrol.design`).
"""

from __future__ import annotations

import control
import numpy as np

from ..errors import InputError, UnstableSystemError
from .freqresp import freqresp

__all__ = ["closed_loop", "closed_loop_matrix", "identity", "reduce_controller", "scale_plant", "spectral_abscissa"]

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
