"""Named layouts of the NLP's flat vectors: blocks by name, each checked by its shape.

CasADi's solver takes one parameter vector and one constraint vector. A :class:`Layout`
names their blocks once (name, shape) and is the only place their order lives: values are
packed by name (:meth:`Layout.pack`: every block given, each with exactly its shape) and read
back by name (:meth:`Layout.unpack`, :meth:`Layout.slice`). A matrix block is flattened
column-major, as ``casadi.vec`` and ``casadi.reshape`` do, so the symbols
(:meth:`Layout.symbols`) and the numbers packed into them line up.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from optgesture.errors import OptGestureError


class LayoutError(OptGestureError, ValueError):
    """A vector's blocks were given wrongly: one missing, unknown, or of the wrong shape."""


@dataclass(frozen=True)
class Block:
    """One named block of a flat vector.

    Attributes:
        name: the block's name.
        shape: ``()`` a scalar, ``(n,)`` a vector, ``(rows, cols)`` a matrix (flattened
            column-major).

    """

    name: str
    shape: tuple[int, ...]

    @property
    def size(self) -> int:
        """The number of entries of the block."""
        return int(np.prod(self.shape, dtype=int))


@dataclass(frozen=True)
class Layout:
    """The blocks of a flat vector, in order.

    Attributes:
        name: what the vector is (``parameter``, ``constraint``), for messages.
        blocks: the blocks in the vector's order; their names are unique.

    """

    name: str
    blocks: tuple[Block, ...]

    def __post_init__(self) -> None:
        """Refuse a layout that names a block twice."""
        names = [b.name for b in self.blocks]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise LayoutError(f"the {self.name} layout names {', '.join(twice)} more than once")

    @classmethod
    def of(cls, name: str, **shapes: int | tuple[int, ...]) -> Layout:
        """A layout from ``block=shape`` keywords, in their order (an int: a vector)."""
        blocks = tuple(
            Block(k, (int(s),) if isinstance(s, int) else tuple(int(d) for d in s))
            for k, s in shapes.items()
        )
        return cls(name, blocks)

    @cached_property
    def _slices(self) -> dict[str, slice]:
        out, start = {}, 0
        for b in self.blocks:
            out[b.name] = slice(start, start + b.size)
            start += b.size
        return out

    @property
    def names(self) -> tuple[str, ...]:
        """The blocks' names, in order."""
        return tuple(b.name for b in self.blocks)

    @property
    def size(self) -> int:
        """The length of the whole vector."""
        return sum(b.size for b in self.blocks)

    def block(self, name: str) -> Block:
        """The block of a name.

        Raises:
            LayoutError: no block has that name (the valid names listed).

        """
        for b in self.blocks:
            if b.name == name:
                return b
        raise LayoutError(
            f"the {self.name} layout has no block {name!r}; valid: {', '.join(self.names)}"
        )

    def slice(self, name: str) -> slice:
        """Where a block lies in the vector."""
        self.block(name)
        return self._slices[name]

    def pack(self, **blocks: object) -> np.ndarray:
        """The vector of the blocks given by name, in the layout's order.

        Args:
            **blocks: every block's value, each of exactly the block's shape (a scalar block
                takes a number).

        Raises:
            LayoutError: a block is missing, unknown, or of another shape (its name, the
                expected and the given shapes named).

        """
        unknown = sorted(set(blocks) - set(self.names))
        if unknown:
            raise LayoutError(
                f"the {self.name} layout has no block {', '.join(unknown)}; "
                f"valid: {', '.join(self.names)}"
            )
        missing = [n for n in self.names if n not in blocks]
        if missing:
            raise LayoutError(f"{self.name} block {', '.join(missing)} not given")
        parts = []
        for b in self.blocks:
            value = np.asarray(blocks[b.name], dtype=float)
            if value.shape != b.shape:
                raise LayoutError(
                    f"{self.name} block {b.name!r} has shape {value.shape} "
                    f"({value.size} values), expected {b.shape} ({b.size})"
                )
            parts.append(value.ravel(order="F"))
        return np.concatenate(parts) if parts else np.zeros(0)

    def unpack(self, vector: np.ndarray) -> dict[str, np.ndarray]:
        """The blocks of a vector by name, each in its shape.

        Raises:
            LayoutError: the vector is not this layout's length.

        """
        v = np.asarray(vector, dtype=float).ravel()
        if v.size != self.size:
            raise LayoutError(f"a {self.name} vector of {v.size} values, expected {self.size}")
        return {b.name: v[self._slices[b.name]].reshape(b.shape, order="F") for b in self.blocks}

    def symbols(self, prefix: str) -> tuple[ca.SX, dict[str, ca.SX]]:
        """One symbolic vector of the layout and its blocks by name, as matrices.

        Args:
            prefix: the symbols' name (``p``: ``p_0``, ``p_1``, ...).

        Returns:
            The (size, 1) vector and each block reshaped column-major: a scalar or vector block
            as a column, a matrix block as (rows, cols).

        """
        v = ca.SX.sym(prefix, self.size)
        out = {}
        for b in self.blocks:
            rows, cols = b.shape if len(b.shape) == 2 else (b.size, 1)
            out[b.name] = ca.reshape(v[self._slices[b.name]], rows, cols)
        return v, out
