"""Froude scaling between model and full scale (SPEC §2).

With scale ratio λ (full/model): lengths ×λ, speeds and times ×√λ, forces ×λ³,
moments ×λ⁴, frequencies ÷√λ, accelerations and angles unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import require_range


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

    def speed_to_full(self, speed_model: float) -> float:
        """Model speed [m/s] to full-scale speed [m/s]: ×√λ.

        Parameters
        ----------
        speed_model : float
            Model speed [m/s].
        """
        return speed_model * math.sqrt(self.ratio)

    def speed_to_model(self, speed_full: float) -> float:
        """Full-scale speed [m/s] to model speed [m/s]: ÷√λ.

        Parameters
        ----------
        speed_full : float
            Full-scale speed [m/s].
        """
        return speed_full / math.sqrt(self.ratio)

    def time_to_full(self, t_model: float) -> float:
        """Model time [s] to full-scale time [s]: ×√λ.

        Parameters
        ----------
        t_model : float
            Model time [s].
        """
        return t_model * math.sqrt(self.ratio)

    def time_to_model(self, t_full: float) -> float:
        """Full-scale time [s] to model time [s]: ÷√λ.

        Parameters
        ----------
        t_full : float
            Full-scale time [s].
        """
        return t_full / math.sqrt(self.ratio)

    def length_to_full(self, length_model: float) -> float:
        """Model length [m] to full-scale length [m]: ×λ.

        Parameters
        ----------
        length_model : float
            Model length [m].
        """
        return length_model * self.ratio

    def length_to_model(self, length_full: float) -> float:
        """Full-scale length [m] to model length [m]: ÷λ.

        Parameters
        ----------
        length_full : float
            Full-scale length [m].
        """
        return length_full / self.ratio

    def force_to_model(self, force_full: float) -> float:
        """Full-scale force [N] to model force [N]: ÷λ³ (same fluid density assumed).

        Parameters
        ----------
        force_full : float
            Full-scale force [N].
        """
        return force_full / self.ratio**3
