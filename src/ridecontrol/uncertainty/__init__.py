"""Uncertain models: the parameter box of the heave/pitch coefficients and its LFT.

Each public name is defined in :mod:`.lft` and re-exported here.

ParameterBox, parameter_box
    The relative uncertainty of each coefficient, and the box of a design case.
UncertainPlant, uncertain_plant
    The heave/pitch plant as an upper LFT in the normalised parameters.
upper_lft_matrices
    The matrices of that LFT.
COEFFICIENT_NAMES
    The names of the uncertain coefficients, in the order of Δ.
"""

from .lft import (
    COEFFICIENT_NAMES,
    ParameterBox,
    UncertainPlant,
    parameter_box,
    uncertain_plant,
    upper_lft_matrices,
)

__all__ = [
    "COEFFICIENT_NAMES",
    "ParameterBox",
    "UncertainPlant",
    "parameter_box",
    "uncertain_plant",
    "upper_lft_matrices",
]
