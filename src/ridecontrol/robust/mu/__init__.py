"""μ analysis: bounds of the structured singular value of a matrix or a stack of them.

The package imports only numpy, scipy and :mod:`ridecontrol.errors`; the D–K synthesis
of :mod:`ridecontrol.robust` and the WPC design of :mod:`ridecontrol.design` use it.
Import from here (``from ridecontrol.robust.mu import mussv``): the underscored modules
are its private layout.

Block structures
----------------
BlockKind
    Kind of one uncertainty block (repeated real or complex scalar, full complex).
Block
    One block with its rows and columns in Δ.
BlockStructure
    The parsed structure of Δ, with :meth:`~BlockStructure.structured_norm` and
    :meth:`~BlockStructure.off_structure_norm`.
parse_blocks
    Parse a MATLAB-``mussv`` block list (``[-k, 0]`` real, ``[k, 0]`` complex scalar,
    ``[r, c]`` full block).
check_matrix
    Check that a matrix (stack) fits a structure.

Bounds
------
mussv
    Upper and lower bounds of μ with their certificates (:class:`MuResult`).
MuResult
    The bounds, the Young–Newlin–Doyle D–G certificate and the destabilising Δ.
mu_branch_and_bound
    Branch and bound on the real parameters: μ bracketed to a chosen gap
    (:class:`BranchResult`).
BranchResult
    The bracket, its certificates and the search's record.

Upper bound (used by :func:`mussv`)
-----------------------------------
mu_upper_bound
    The Fan–Tits–Doyle D–G bound ``inf λ_max(H)`` by soft-max continuation (Newton on
    scalar-D structures, BFGS otherwise; exact σ̄ minimisation on all-complex ones).
fast_mu_upper_bound
    The same in the shorter continuation of a D–K loop's intermediate analyses.
UpperBound
    The bound with its parameters and scalings.

Lower bound (used by :func:`mussv`)
-----------------------------------
verified_lower_bound
    The search that suits the structure, seeded, with its Δ checked.
LowerBound
    An achieved lower bound and its Δ.

Private modules
---------------
``_blocks`` (structures), ``_scaling`` (D–G scalings and their parameters), ``_upper``
(upper bound and its constants), ``_upper_newton`` (its exact-Hessian trust-region
Newton), ``_upper_complex`` (its all-complex exact σ̄ path), ``_lower`` (power
iteration, mixed and real lower-bound searches), ``_lower_seeds`` (their seeding and
the Δ check), ``_mussv``, ``_branch`` (branch and bound) and ``_optimise`` (the
batched 1-D convex minimiser and BFGS, which know nothing of μ).
"""

from __future__ import annotations

from ._blocks import Block, BlockKind, BlockStructure, check_matrix, parse_blocks
from ._branch import BranchResult, mu_branch_and_bound
from ._lower import LowerBound
from ._lower_seeds import verified_lower_bound
from ._mussv import MuResult, mussv
from ._upper import UpperBound, fast_mu_upper_bound, mu_upper_bound

__all__ = ["Block", "BlockKind", "BlockStructure", "BranchResult", "LowerBound", "MuResult", "UpperBound",
           "check_matrix", "fast_mu_upper_bound", "mu_branch_and_bound", "mu_upper_bound", "mussv", "parse_blocks",
           "verified_lower_bound"]
