"""Allocation of a heave-force / pitch-moment demand to fin, flap and trim-tab angles.

See ``docs/allocation.md``. Each public name is defined in one module and re-exported here.

Allocator, AllocationResult (:mod:`.base`)
    The interface of an allocation rule, and the angles it returns.
ExactAllocator (:mod:`.exact`)
    The exact solution on the limits' box.
GeneticPatternAllocator, GeneticPatternParameters (:mod:`.genetic`)
    The paper's genetic algorithm with pattern search, and its parameters.
PseudoInverseAllocator (:mod:`.pinv`)
    The pseudo-inverse, clipped to the limits.
"""

from .base import AllocationResult, Allocator
from .exact import ExactAllocator
from .genetic import GeneticPatternAllocator, GeneticPatternParameters
from .pinv import PseudoInverseAllocator

__all__ = ["AllocationResult", "Allocator", "ExactAllocator", "GeneticPatternAllocator",
           "GeneticPatternParameters", "PseudoInverseAllocator"]
