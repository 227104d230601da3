"""Skogestad & Postlethwaite's distillation column with input uncertainty and a performance weight.

Multivariable Feedback Control, 2nd ed., §8.12 (the same plant as benchmarks/musyn.py,
rebuilt here so the tests stand alone), and the coarse frequency grid the μ-synthesis
tests use on it to stay fast.
"""

import control
import numpy as np

GRID = np.logspace(-3, 3, 31)  # rad/s, coarse: few points keep the D-K tests fast


def distillation_plant() -> control.StateSpace:
    """S&P §8.12 generalised plant: inputs [u_Δ, w, u], outputs [W_I u, W_P e, −G(u + u_Δ) − w].

    G = G0/(75 s + 1), W_I = (s + 0.2)/(0.5 s + 1), W_P = 0.5 (10 s + 1)/(10 s + 1e-5).

    Returns
    -------
    control.StateSpace
        The generalised plant (2 uncertainty, 2 disturbance and 2 control inputs).
    """
    G0 = np.array([[87.8, -86.4], [108.2, -109.6]])
    eye, zero = np.eye(2), np.zeros((2, 2))
    p = 1e-6
    A = np.block([[-eye / 75.0, zero, zero], [zero, -2.0 * eye, zero], [G0, zero, -p * eye]])
    B = np.block([[eye / 75.0, zero, eye / 75.0], [zero, zero, eye], [zero, eye, zero]])
    C = np.block([[zero, -3.6 * eye, zero], [0.5 * G0, zero, (0.05 - 0.5 * p) * eye], [-G0, zero, zero]])
    D = np.block([[zero, zero, 2.0 * eye], [zero, 0.5 * eye, zero], [zero, -eye, zero]])
    return control.StateSpace(A, B, C, D)
