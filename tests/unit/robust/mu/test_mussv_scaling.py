"""mussv at extreme scales (issue 10, item 7): μ is homogeneous, μ(cM) = |c| μ(M).

Before the fix a matrix scaled by 1e-160 gave an upper bound below σ̄ for one full
block, at 1e-170 the upper bound was 0 while the lower bound was positive, and at
1e±150 a LinAlgError escaped.
"""

import numpy as np
import pytest

from ridecontrol.errors import InputError
from ridecontrol.robust.mu import mussv

SCALES = [1e-300, 1e-170, 1e-160, 1.0, 1e150, 1e300]

# (name, blocks, matrix size n): one full complex block (μ = σ̄), a diagonal complex structure,
# a mixed real/complex structure as the WPC design uses.
STRUCTURES = [
    ("full", [[3, 3]], 3),
    ("diagonal complex", [[1, 1], [1, 1], [1, 1]], 3),
    ("mixed", [[-1, 0], [-1, 0], [2, 2]], 4),
]


def _matrix(n: int, rng: np.random.Generator) -> np.ndarray:
    return rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))


@pytest.mark.parametrize("scale", SCALES)
@pytest.mark.parametrize("index", range(len(STRUCTURES)), ids=[s[0] for s in STRUCTURES])
def test_bounds_scale_with_the_matrix(rng, index, scale):
    """At each scale: lower ≤ upper; upper ≥ σ̄(M) for a full block and ≥ ρ(M) for the complex
    structures (they contain Δ = δI); the scaled bounds equal the bounds of the unscaled matrix
    times the scale (relative 1e-9)."""
    name, blocks, n = STRUCTURES[index]
    M_unit = _matrix(n, rng)
    ref = mussv(M_unit, blocks)
    r = mussv(M_unit * scale, blocks)
    upper, lower = float(r.upper), float(r.lower)
    assert np.isfinite(upper) and np.isfinite(lower)
    assert lower <= upper * (1 + 1e-9)
    assert upper == pytest.approx(float(ref.upper) * scale, rel=1e-9)
    assert lower == pytest.approx(float(ref.lower) * scale, rel=1e-9)
    if name == "full":
        assert upper >= np.linalg.norm(M_unit, 2) * scale * (1 - 1e-9)
    if name != "mixed":  # complex structures contain δI, so μ ≥ ρ(M)
        assert upper >= np.max(np.abs(np.linalg.eigvals(M_unit))) * scale * (1 - 1e-9)
    assert lower > 0.0  # a destabilising Δ is found at every scale


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_matrix_is_refused_naming_M(rng, bad):
    """NaN or infinite entries raise InputError with field 'M' (not a LinAlgError or a silent NaN)."""
    M = _matrix(3, rng)
    M[1, 2] = bad
    with pytest.raises(InputError) as err:
        mussv(M, [[3, 3]])
    assert err.value.field == "M"


def test_zero_matrix_has_zero_mu():
    """μ(0) = 0 for any structure (the normalisation leaves the zero matrix alone)."""
    r = mussv(np.zeros((3, 3)), [[1, 1], [1, 1], [1, 1]])
    assert float(r.upper) == 0.0 and float(r.lower) == 0.0
