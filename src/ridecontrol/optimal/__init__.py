"""Optimal actuation: the clairvoyant limit of the actuators and the constraint-aware MPC ride controller.

Models (:mod:`.actuation`, :mod:`.objectives`, :mod:`.limit`, :mod:`.mpc`) build
quadratic programmes; solvers (:mod:`.qp`) answer them through one small interface.
"""
