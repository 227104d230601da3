"""Uncertainty block structures in MATLAB ``mussv`` convention.

A structure is a sequence of pairs ``[a, b]``:

* ``[-k, 0]`` — a repeated real scalar ``δ I_k`` (δ real);
* ``[k, 0]`` — a repeated complex scalar ``δ I_k``;
* ``[r, c]`` with ``r, c ≥ 1`` — an ``r × c`` full complex block
  (``[1, 1]`` and ``[1, 0]`` are both a 1×1 complex scalar).

``Δ = blockdiag(Δ_1, …)`` has shape ``(m, n)`` with ``m = Σ r_i`` and
``n = Σ c_i``, so that it closes the loop around an ``n × m`` matrix ``M`` and
``det(I_n − M Δ)`` is ``n × n``. Block *i* reads the rows ``col_slice`` of ``M``'s
output (``n``-space, the columns of Δ_i) and drives the columns ``row_slice`` of
``M``'s input (``m``-space, the rows of Δ_i).
"""

from __future__ import annotations

import enum
import inspect
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...errors import InputError


class BlockKind(enum.Enum):
    """Kind of one uncertainty block.

    Parameters
    ----------
    value : str
        ``"real"``, ``"complex-repeated"`` or ``"complex-full"``: ``BlockKind("real")`` is
        :attr:`REAL_REPEATED`.
    """

    # How a member is looked up by value (inspect would show EnumType.__call__'s functional-API signature).
    __signature__ = inspect.Signature([inspect.Parameter("value", inspect.Parameter.POSITIONAL_ONLY)])

    REAL_REPEATED = "real"
    COMPLEX_REPEATED = "complex-repeated"
    COMPLEX_FULL = "complex-full"


@dataclass(frozen=True)
class Block:
    """One block Δ_i of the structure.

    Parameters
    ----------
    kind : BlockKind
        Real repeated scalar, complex repeated scalar or full complex block.
    rows, cols : int
        Size of Δ_i (``rows × cols``); equal for scalar blocks.
    row_start : int
        Offset of Δ_i's rows in Δ (= offset in ``M``'s columns, ``m``-space).
    col_start : int
        Offset of Δ_i's columns in Δ (= offset in ``M``'s rows, ``n``-space).
    """

    kind: BlockKind
    rows: int
    cols: int
    row_start: int
    col_start: int

    @property
    def row_slice(self) -> slice:
        """Indices of this block in ``m``-space (Δ rows, ``M`` columns)."""
        return slice(self.row_start, self.row_start + self.rows)

    @property
    def col_slice(self) -> slice:
        """Indices of this block in ``n``-space (Δ columns, ``M`` rows)."""
        return slice(self.col_start, self.col_start + self.cols)

    @property
    def is_real(self) -> bool:
        """True for a repeated real scalar."""
        return self.kind is BlockKind.REAL_REPEATED

    @property
    def is_scalar(self) -> bool:
        """True for a repeated (real or complex) scalar block ``δ I_k``."""
        return self.kind is not BlockKind.COMPLEX_FULL

    @property
    def has_scalar_d(self) -> bool:
        """True when the commuting D scaling of this block is a scalar times identity.

        That holds for full blocks and for 1×1 scalar blocks; repeated scalars of size
        k > 1 commute with any invertible k×k matrix.
        """
        return self.kind is BlockKind.COMPLEX_FULL or self.rows == 1


@dataclass(frozen=True)
class BlockStructure:
    """A parsed block structure.

    Parameters
    ----------
    blocks : tuple of Block
        The blocks, in order.
    n : int
        Rows of ``M`` (= columns of Δ).
    m : int
        Columns of ``M`` (= rows of Δ).
    """

    blocks: tuple[Block, ...]
    n: int
    m: int

    @property
    def has_real(self) -> bool:
        """True if any block is a real scalar."""
        return any(b.is_real for b in self.blocks)

    @property
    def has_complex(self) -> bool:
        """True if any block is complex."""
        return any(not b.is_real for b in self.blocks)

    @property
    def real_blocks(self) -> tuple[Block, ...]:
        """The real scalar blocks, in order."""
        return tuple(b for b in self.blocks if b.is_real)

    @property
    def complex_blocks(self) -> tuple[Block, ...]:
        """The complex blocks, in order."""
        return tuple(b for b in self.blocks if not b.is_real)

    def pairs(self) -> np.ndarray:
        """The structure back in MATLAB convention, one ``[a, b]`` row per block.

        Returns
        -------
        ndarray, shape (n_blocks, 2)
            ``[-k, 0]`` real, ``[k, 0]`` repeated complex, ``[r, c]`` full complex
            (a 1×1 complex scalar as ``[1, 1]``).
        """
        return np.array([[-b.rows, 0] if b.is_real else [b.rows, 0 if b.kind is BlockKind.COMPLEX_REPEATED else b.cols]
                         for b in self.blocks], dtype=int)

    def assemble(self, parts: Sequence[np.ndarray]) -> np.ndarray:
        """Assemble ``Δ = blockdiag(parts)`` of shape ``(..., m, n)``.

        Parameters
        ----------
        parts : sequence of ndarray
            One array per block, shape ``(..., rows_i, cols_i)``; a scalar block may be
            given as ``(...,)`` or ``(..., 1, 1)`` values of δ and is expanded to δ I.

        Returns
        -------
        ndarray
            The block-diagonal Δ.
        """
        arrays = [np.asarray(p) for p in parts]
        as_scalar = [b.is_scalar and (a.ndim < 2 or a.shape[-2:] != (b.rows, b.cols))
                     for a, b in zip(arrays, self.blocks)]
        lead = np.broadcast_shapes(*(a.shape if s else a.shape[:-2]
                                     for a, s in zip(arrays, as_scalar)))
        delta = np.zeros(lead + (self.m, self.n), dtype=complex)
        for a, b, s in zip(arrays, self.blocks, as_scalar):
            # a scalar block given by its value(s) δ is expanded to δ I_k
            delta[..., b.row_slice, b.col_slice] = a[..., None, None] * np.eye(b.rows) if s else a
        return delta

    def extract(self, delta: np.ndarray) -> list[np.ndarray]:
        """Split a block-diagonal ``Δ (..., m, n)`` into its blocks.

        Parameters
        ----------
        delta : ndarray
            Array of shape ``(..., m, n)``.

        Returns
        -------
        list of ndarray
            Block *i* as ``(..., rows_i, cols_i)``.
        """
        return [delta[..., b.row_slice, b.col_slice] for b in self.blocks]

    def structured_norm(self, delta: np.ndarray) -> np.ndarray:
        """``σ̄(Δ)`` of a Δ in the structure: the largest norm of its diagonal blocks.

        Parameters
        ----------
        delta : ndarray
            A perturbation (or a stack of them) in the ``(..., m, n)`` layout.

        Returns
        -------
        ndarray
            Largest singular value per perturbation, shape ``(...,)``.
        """
        out = np.zeros(delta.shape[:-2])
        for part in self.extract(delta):
            out = np.maximum(out, np.linalg.svd(part, compute_uv=False)[..., 0])
        return out

    def off_structure_norm(self, delta: np.ndarray) -> np.ndarray:
        """Largest deviation of ``delta`` from the structure (0 if it is in it).

        Measures entries outside the diagonal blocks, imaginary parts of real blocks
        and the non-scalar part of repeated scalar blocks.

        Parameters
        ----------
        delta : ndarray
            A perturbation (or a stack of them) in the ``(..., m, n)`` layout.

        Returns
        -------
        ndarray
            Max-abs deviation per perturbation, shape ``(...,)``.
        """
        delta = np.asarray(delta)
        mask = np.ones((self.m, self.n), dtype=bool)
        dev = np.zeros(delta.shape[:-2])
        for b in self.blocks:
            mask[b.row_slice, b.col_slice] = False
            part = delta[..., b.row_slice, b.col_slice]
            if b.is_scalar:
                mean = np.trace(part, axis1=-2, axis2=-1) / b.rows
                resid = part - mean[..., None, None] * np.eye(b.rows)
                dev = np.maximum(dev, np.abs(resid).max(axis=(-2, -1)))
                if b.is_real:
                    dev = np.maximum(dev, np.abs(mean.imag))
        if mask.any():
            dev = np.maximum(dev, np.abs(delta[..., mask]).max(axis=-1))
        return dev


def parse_blocks(blocks: Sequence[Sequence[int]] | np.ndarray) -> BlockStructure:
    """Parse a MATLAB-``mussv`` block structure.

    Parameters
    ----------
    blocks : sequence of pairs of int
        ``[-k, 0]`` repeated real scalar, ``[k, 0]`` repeated complex scalar,
        ``[r, c]`` full complex ``r × c`` block (``r, c ≥ 1``).

    Returns
    -------
    BlockStructure
        The parsed structure.

    Raises
    ------
    InputError
        If ``blocks`` is empty, not a list of integer pairs, or has an entry outside
        the three allowed forms.
    """
    try:
        arr = np.asarray(blocks, dtype=float)
    except (TypeError, ValueError) as err:
        raise InputError("blocks", f"must be a sequence of [a, b] integer pairs: {err}") from err
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] == 0:
        raise InputError("blocks", f"must be a non-empty sequence of [a, b] integer pairs, "
                                   f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or not np.all(arr == np.round(arr)):
        raise InputError("blocks", "entries must be integers")
    out: list[Block] = []
    row = col = 0
    for i, (a, b) in enumerate(arr.astype(int)):
        if a < 0 and b == 0:
            kind, r, c = BlockKind.REAL_REPEATED, -a, -a
        elif a > 0 and b == 0:
            kind, r, c = (BlockKind.COMPLEX_FULL if a == 1 else BlockKind.COMPLEX_REPEATED), a, a
        elif a > 0 and b > 0:
            kind, r, c = BlockKind.COMPLEX_FULL, a, b
        else:
            raise InputError(f"blocks[{i}]", f"[{a}, {b}] is not one of [-k, 0] (real), "
                                             "[k, 0] (repeated complex) or [r, c] (full), k, r, c >= 1")
        out.append(Block(kind, r, c, row, col))
        row += r
        col += c
    return BlockStructure(tuple(out), n=col, m=row)


def check_matrix(M: np.ndarray, structure: BlockStructure) -> np.ndarray:
    """Return ``M`` as a complex array of shape ``(..., n, m)`` matching ``structure``.

    Parameters
    ----------
    M : array_like
        Matrix or stack of matrices.
    structure : BlockStructure
        The block structure it is closed with.

    Returns
    -------
    ndarray
        ``M`` as complex128.

    Raises
    ------
    InputError
        If the trailing shape is not ``(n, m)`` or ``M`` has non-finite entries.
    """
    A = np.asarray(M, dtype=complex)
    if A.ndim < 2 or A.shape[-2:] != (structure.n, structure.m):
        raise InputError("M", f"trailing shape must be (n, m) = ({structure.n}, {structure.m}) "
                              f"for the given blocks, got {A.shape}")
    if not np.all(np.isfinite(A)):
        raise InputError("M", "must have finite entries")
    return A
