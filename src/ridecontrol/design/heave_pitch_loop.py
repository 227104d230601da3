"""The WPC heave/pitch loop closed by a ride controller: its linear RMS and its vertex stability.

:func:`closed_loop_rms` predicts the RMS motion and demand in a sea from the
constant-coefficient model; :func:`vertex_check` closes the loop on the perturbed
model at every vertex of the parameter box. Both build on the generic
interconnections of :mod:`ridecontrol.robust.interconnect`.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from ..model.dofs import CONTROL_INPUTS, MOTIONS, WAVE_INPUTS
from ..model.coefficients import HeavePitchCoefficients
from ..model.statespace import vessel_statespace
from ..robust.freqresp import freqresp
from ..robust.interconnect import closed_loop_matrix, spectral_abscissa
from ..uncertainty.lft import UncertainPlant

__all__ = ["VertexCheck", "closed_loop_rms", "vertex_check"]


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
