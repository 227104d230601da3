"""Froude scaling between model and full scale (SPEC §2).

With scale ratio λ (full/model): lengths ×λ, speeds and times ×√λ, forces ×λ³,
moments ×λ⁴, frequencies ÷√λ, accelerations and angles unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError, require_range

__all__ = ["FROUDE_POWER", "FroudeScale"]

FROUDE_POWER: dict[str, float] = {
    "m": 1.0, "rad": 0.0, "m/s": 0.5, "rad/s": -0.5, "m/s^2": 0.0, "rad/s^2": -1.0,
    "N": 3.0, "N m": 4.0, "J": 4.0, "s": 0.5, "kg": 3.0, "kg m^2": 5.0,
}
"""Units → Froude exponent p: full-scale value = model value × λ**p (same fluid density)."""


@dataclass(frozen=True)
class FroudeScale:
    """A Froude scale ratio λ = full-scale length / model length.

    Parameters
    ----------
    ratio : float
        λ; 1.0 means full scale.
    """

    ratio: float = 1.0

    def __post_init__(self) -> None:
        require_range("model_scale", self.ratio, 0.0, None, low_inclusive=False)

    @property
    def is_full_scale(self) -> bool:
        """Whether λ is 1."""
        return self.ratio == 1.0

    def factor(self, units: str) -> float:
        """Full-scale value ÷ model value for a quantity in these units: λ**p (:data:`FROUDE_POWER`).

        Parameters
        ----------
        units : str
            Units as written in the datasets, one of :data:`FROUDE_POWER`'s keys.

        Returns
        -------
        float
            λ**p; the half power is taken with ``math.sqrt`` (exact for speeds and times).

        Raises
        ------
        InputError
            If the units are not in :data:`FROUDE_POWER`.
        """
        if units not in FROUDE_POWER:
            raise InputError("units", f"{units!r} has no Froude scaling; known units: {', '.join(FROUDE_POWER)}")
        power = FROUDE_POWER[units]
        whole = math.floor(power)
        return self.ratio**whole * (math.sqrt(self.ratio) if power != whole else 1.0)

    def to_full(self, value: float, units: str) -> float:
        """A model-scale value to full scale: × λ**p.

        Parameters
        ----------
        value : float
            Model-scale value.
        units : str
            Its units (see :meth:`factor`).

        Returns
        -------
        float
            The full-scale value.
        """
        return value * self.factor(units)

    def to_model(self, value: float, units: str) -> float:
        """A full-scale value to model scale: ÷ λ**p.

        The inverse of :meth:`to_full`; what a tank test at this scale would
        measure for a full-scale quantity (same fluid density assumed).

        Parameters
        ----------
        value : float or numpy.ndarray
            Full-scale value(s).
        units : str
            Units of `value`, a key of :data:`FROUDE_POWER`.

        Returns
        -------
        float
            The model-scale value.

        Examples
        --------
        The paper's 41 kn (21.09 m/s) at the 1:22 model scale of its tank tests:

        >>> round(FroudeScale(22.0).to_model(21.09, "m/s"), 3)
        4.496
        """
        return value / self.factor(units)
