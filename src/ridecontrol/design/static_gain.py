"""The static-stability rule of a ride controller and the roll-off that keeps to it.

Ride control must not undo the ship's static stability (the paper's rule): with
``u = K y`` the controller's zero-frequency heave and pitch gains remove that much of
the hydrostatic stiffness C33 and C55, and :func:`static_gain_check` holds them below
a fraction of it. :func:`static_rolloff` is the washout that takes the static gain
out of a designed controller.
"""

from __future__ import annotations

import control
import numpy as np

from ..errors import require_range
from ..model.coefficients import HeavePitchCoefficients

__all__ = ["STATIC_GAIN_LIMIT", "static_gain_check", "static_rolloff"]

#: Limit of the static stability rule: |K(0)| on heave/pitch below this fraction of C33/C55.
STATIC_GAIN_LIMIT: float = 0.1


def static_gain_check(K: control.StateSpace, coefficients: HeavePitchCoefficients,
                      limit: float = STATIC_GAIN_LIMIT) -> dict:
    """The controller's zero-frequency heave and pitch gains against the hydrostatic stiffness.

    With ``u = K y`` a positive ``K(0)[0, 0]`` (N/m) removes that much of C33 and a
    positive ``K(0)[1, 1]`` (N m/rad) that much of C55 from the ship's restoring; the
    rule (the paper's: ride control must not undo static stability) is
    ``|K(0)[i, i]| < limit × C_ii``.

    Parameters
    ----------
    K : control.StateSpace
        Controller in physical units, ``[heave m, pitch rad] → [F_u N, M_u N m]``.
    coefficients : HeavePitchCoefficients
        Its ``stiffness`` gives C33 and C55.
    limit : float
        Allowed fraction.

    Returns
    -------
    dict
        ``heave_fraction``, ``pitch_fraction`` (signed K(0)_ii / C_ii; positive softens),
        ``limit``, ``passed`` and ``dc_gain`` (the 2×2 K(0) as nested lists).
    """
    a, b, c, d = (np.asarray(m, dtype=float) for m in (K.A, K.B, K.C, K.D))
    n = a.shape[0]
    dc = d.reshape(2, 2) - (c.reshape(2, n) @ np.linalg.solve(a.reshape(n, n), b.reshape(n, 2)) if n else 0.0)
    stiff = np.diag(np.asarray(coefficients.stiffness, dtype=float))
    frac = np.diag(dc) / stiff
    return {"heave_fraction": float(frac[0]), "pitch_fraction": float(frac[1]), "limit": float(limit),
            "passed": bool(np.all(np.abs(frac) < limit)), "dc_gain": dc.tolist()}


def static_rolloff(corner: float, floor: float) -> control.StateSpace:
    """Integral-free low-frequency roll-off (washout) ``(s + floor·a)/(s + a)`` on each control input.

    In series with the controller it scales the zero-frequency gain by ``floor``
    (``floor = 0``: a washout ``s/(s + a)``, no static gain at all) and leaves
    frequencies well above ``a`` nearly unchanged (phase lead ≈ a/ω rad).

    Parameters
    ----------
    corner : float
        ``a`` [rad/s] (> 0).
    floor : float
        Zero-frequency gain, in [0, 1].

    Returns
    -------
    control.StateSpace
        2×2 diagonal filter.
    """
    corner = require_range("corner", corner, 0.0, None, low_inclusive=False)
    floor = require_range("floor", floor, 0.0, 1.0)
    a = corner * np.eye(2)
    return control.ss(-a, (floor - 1.0) * a, np.eye(2), np.eye(2))
