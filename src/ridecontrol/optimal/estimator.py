"""Wave-disturbance model and Kalman filter of the MPC: the μ design's output disturbance, made stochastic.

The μ design models the wave-induced heave and pitch as an output disturbance
``d = W_d(s) w`` with one band-pass per dof (:func:`ridecontrol.design.weights.band_pass`,
centre, damping and floor from the design case). Here ``w`` is white noise whose
intensity makes each stationary ``d_k`` have the design sea's standard deviation
``σ_k = a_k/2``. The measurement is ``y = C x + d + v`` with ``x`` the control-driven
vessel state (known from the commands through the model) and ``v`` the sensor
noise of the design (``W_n``); a steady-state Kalman filter estimates the
disturbance state. The predicted disturbance outputs (motion and, for the bow
acceleration, its second derivative) are the filter's free response.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm, solve_continuous_lyapunov, solve_discrete_are

__all__ = ["DisturbanceModel", "disturbance_model"]


@dataclass(frozen=True)
class DisturbanceModel:
    """Discrete-time wave-disturbance model at the control step.

    Parameters
    ----------
    a : ndarray, shape (4, 4)
        Continuous state matrix (two band-passes).
    c_motion : ndarray, shape (2, 4)
        ``d = [heave, pitch]`` from the state.
    phi : ndarray, shape (4, 4)
        ``e^{A h}``.
    process : ndarray, shape (4, 4)
        Covariance of the state noise over one step.
    noise : ndarray, shape (2, 2)
        Covariance of the measurement noise.
    gain : ndarray, shape (4, 2)
        Steady-state Kalman gain (measurement update).
    dt : float
        Control step h [s].
    """

    a: np.ndarray
    c_motion: np.ndarray
    phi: np.ndarray
    process: np.ndarray
    noise: np.ndarray
    gain: np.ndarray
    dt: float

    def outputs_map(self, x_bow: float) -> np.ndarray:
        """The five objective outputs of the disturbance (heave, pitch, their second derivatives, bow acceleration).

        Parameters
        ----------
        x_bow : float
            Bow position [m].

        Returns
        -------
        ndarray, shape (5, 4)
            Rows over the disturbance state (expected values: the noise has zero mean).
        """
        acc = self.c_motion @ self.a @ self.a
        return np.vstack([self.c_motion, acc, acc[0] - x_bow * acc[1]])


def disturbance_model(centre: np.ndarray, damping: np.ndarray, amplitude: np.ndarray, floor: float,
                      sensor_noise: tuple[float, float], dt: float) -> DisturbanceModel:
    """Build the disturbance model and its Kalman gain from the design case's band.

    The band is passed as its three arrays (the fields of
    :class:`ridecontrol.design.weights.DisturbanceBand`): ``optimal`` sits below the
    design in the layers and does not import it.

    Parameters
    ----------
    centre : ndarray, shape (2,)
        Peak encounter frequency of heave and pitch [rad/s].
    damping : ndarray, shape (2,)
        ζ of each band-pass.
    amplitude : ndarray, shape (2,)
        Significant amplitudes 2σ of heave [m] and pitch [rad].
    floor : float
        Low-frequency floor ε of the band-pass (as in the μ design's ``W_d``).
    sensor_noise : (float, float)
        Standard deviations of heave [m] and pitch [rad] measurement noise.
    dt : float
        Control step [s].

    Returns
    -------
    DisturbanceModel
        The model.
    """
    a = np.zeros((4, 4))
    b = np.zeros((4, 2))
    c = np.zeros((2, 4))
    for k in range(2):
        w0, zeta = centre[k], damping[k]
        i = 2 * k
        a[i:i + 2, i:i + 2] = [[0.0, 1.0], [-w0**2, -2.0 * zeta * w0]]
        b[i + 1, k] = 1.0
        c[k, i:i + 2] = [floor * w0**2, 2.0 * zeta * w0]
    # Unit-intensity response variance per dof, then scale the noise to σ = a/2.
    unit = solve_continuous_lyapunov(a, -b @ b.T)
    variance = np.diag(c @ unit @ c.T)
    b = b * (np.asarray(amplitude) / 2.0 / np.sqrt(variance))[None, :]
    phi, process = _discrete_noise(a, b, dt)
    noise = np.diag(np.asarray(sensor_noise, dtype=float) ** 2)
    gain = _kalman_gain(phi, c, process, noise)
    return DisturbanceModel(a=a, c_motion=c, phi=phi, process=process, noise=noise, gain=gain, dt=dt)


def _discrete_noise(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``Φ = e^{Ah}`` and ``Q = ∫₀ʰ e^{As} B Bᵀ e^{Aᵀs} ds`` by Van Loan's block exponential."""
    n = a.shape[0]
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -a * dt
    block[:n, n:] = b @ b.T * dt
    block[n:, n:] = a.T * dt
    e = expm(block)
    phi = e[n:, n:].T
    return phi, phi @ e[:n, n:]


def _kalman_gain(phi: np.ndarray, c: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Steady-state measurement-update gain ``L = P Cᵀ (C P Cᵀ + R)⁻¹`` of the predicted covariance P."""
    p = solve_discrete_are(phi.T, c.T, q, r)
    return p @ c.T @ np.linalg.inv(c @ p @ c.T + r)
