"""Grids of a workspace map: axes, their ``NAME=LO:HI:N`` form, lines and chunks.

A :class:`Grid` is the Cartesian product of its :class:`Axis` values, in C order (the last axis
varies fastest). Work is organised in **lines** along the last axis (``n_last`` cells with every
other index fixed) and **chunks** (consecutive lines of one block of the second-to-last axis).
Each line is assembled on its own (seeded from the drawn configuration), so how lines are grouped
into chunks, how many processes run them and in which order never changes a number.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import UsageError

#: Largest number of cells of a map.
MAX_CELLS = 10**9
#: Cells per chunk (the unit of work of a task and of a Zarr chunk), by default.
CHUNK_CELLS = 4096


@dataclass(frozen=True)
class Axis:
    """One axis of a grid: ``n`` values evenly spaced from ``lo`` to ``hi``.

    Attributes:
        name: a pose coordinate (``x y z roll pitch yaw``), an actuator or joint name, or
            ``q<i>``; units: length units or radians.
        lo, hi: the ends, ``lo < hi``.
        n: the number of values (at least 2).

    Raises:
        UsageError: an empty name, non-finite ends, ``lo >= hi`` or ``n < 2``.
    """

    name: str
    lo: float
    hi: float
    n: int

    def __post_init__(self) -> None:
        if not self.name:
            raise UsageError("an axis needs a name (NAME=LO:HI:N)")
        if not (math.isfinite(self.lo) and math.isfinite(self.hi)):
            raise UsageError(f"axis {self.name}: the ends must be finite numbers")
        if not self.lo < self.hi:
            raise UsageError(f"axis {self.name}: LO must be less than HI, got {self.lo:g}:"
                             f"{self.hi:g}")
        if int(self.n) < 2:
            raise UsageError(f"axis {self.name}: N must be at least 2, got {self.n}"
                             " (hold a single value with --fix NAME=VALUE)")
        object.__setattr__(self, "n", int(self.n))

    @property
    def values(self) -> np.ndarray:
        """Shape (n,): the axis values (read-only: computed once, shared by every caller)."""
        v = self.__dict__.get("_values")
        if v is None:
            v = np.linspace(self.lo, self.hi, self.n)
            v.setflags(write=False)
            object.__setattr__(self, "_values", v)
        return v

    @property
    def step(self) -> float:
        """The spacing of the values."""
        return (self.hi - self.lo) / (self.n - 1)

    def spec(self) -> str:
        """The ``NAME=LO:HI:N`` form (``repr`` of the ends: it parses back exactly)."""
        return f"{self.name}={self.lo!r}:{self.hi!r}:{self.n}"

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"name": self.name, "lo": self.lo, "hi": self.hi, "n": self.n}


def parse_axis(text: str) -> Axis:
    """``NAME=LO:HI:N`` (e.g. ``x=-0.1:0.1:41``) as an :class:`Axis`.

    Raises:
        UsageError: not of that form, or not a valid axis.
    """
    name, sep, rest = str(text).partition("=")
    parts = rest.split(":")
    if not sep or len(parts) != 3:
        raise UsageError(f"--axis '{text}' must look like NAME=LO:HI:N (e.g. x=-0.1:0.1:41)")
    try:
        lo, hi = float(parts[0]), float(parts[1])
        n = int(parts[2])
    except ValueError:
        raise UsageError(f"--axis '{text}': LO and HI must be numbers and N an integer"
                         " (NAME=LO:HI:N)") from None
    return Axis(name.strip(), lo, hi, n)


def parse_fix(text: str) -> tuple[str, float]:
    """``NAME=VALUE`` as ``(name, value)``.

    Raises:
        UsageError: not of that form, or the value is not a finite number.
    """
    name, sep, value = str(text).partition("=")
    try:
        val = float(value)
    except ValueError:
        val = math.nan
    if not sep or not name.strip() or not math.isfinite(val):
        raise UsageError(f"'{text}' must look like NAME=VALUE with a finite number (e.g."
                         " yaw=0.3)")
    return name.strip(), val


@dataclass(frozen=True)
class Grid:
    """The cells of a map: the product of its axes (C order, the last axis fastest).

    Attributes:
        axes: the axes, distinct names.

    Raises:
        UsageError: no axis, a name repeated, or more than :data:`MAX_CELLS` cells.
    """

    axes: tuple[Axis, ...]

    def __post_init__(self) -> None:
        axes = tuple(self.axes)
        if not axes:
            raise UsageError("a map needs at least one --axis NAME=LO:HI:N")
        names = [a.name for a in axes]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise UsageError(f"axis '{twice[0]}' is given twice")
        size = math.prod(a.n for a in axes)
        if size > MAX_CELLS:
            raise UsageError(f"the grid has {size:,} cells; at most {MAX_CELLS:,} are accepted")
        object.__setattr__(self, "axes", axes)

    @property
    def shape(self) -> tuple[int, ...]:
        """The number of values of each axis."""
        return tuple(a.n for a in self.axes)

    @property
    def size(self) -> int:
        """The number of cells."""
        return math.prod(self.shape)

    @property
    def names(self) -> tuple[str, ...]:
        """The axis names, in order."""
        return tuple(a.name for a in self.axes)

    @property
    def n_lines(self) -> int:
        """The number of lines along the last axis."""
        return self.size // self.shape[-1]

    def line_index(self, line: int) -> tuple[int, ...]:
        """The indices of the other axes (all but the last) of line number ``line``."""
        return tuple(int(i) for i in np.unravel_index(line, self.shape[:-1])) if len(
            self.shape) > 1 else ()

    def cell_values(self, index: Sequence[int]) -> np.ndarray:
        """Shape (len(axes),): the axis values of the cell at ``index``."""
        return np.array([a.values[i] for a, i in zip(self.axes, index, strict=True)])

    def lines_per_chunk(self, chunk_cells: int = CHUNK_CELLS) -> int:
        """Consecutive lines in one chunk: a block of the second-to-last axis (1 for 1 axis)."""
        if len(self.shape) == 1:
            return 1
        return max(1, min(self.shape[-2], int(chunk_cells) // self.shape[-1]))

    def chunk_shape(self, chunk_cells: int = CHUNK_CELLS) -> tuple[int, ...]:
        """The shape of a chunk: 1 along the outer axes, a block of lines, the whole last axis."""
        if len(self.shape) == 1:
            return self.shape
        return (1,) * (len(self.shape) - 2) + (self.lines_per_chunk(chunk_cells),
                                               self.shape[-1])

    def chunk_counts(self, chunk_cells: int = CHUNK_CELLS) -> list[int]:
        """Chunks along each axis (:meth:`chunk_shape` blocks, the last ones maybe smaller)."""
        cs = self.chunk_shape(chunk_cells)
        return [math.ceil(n / c) for n, c in zip(self.shape, cs, strict=True)]

    def chunks(self, chunk_cells: int = CHUNK_CELLS) -> list[tuple[slice, ...]]:
        """The chunks, each as the slices of the grid it covers (C order of the chunks)."""
        return [self.chunk(k, chunk_cells)
                for k in range(math.prod(self.chunk_counts(chunk_cells)))]

    def chunk(self, k: int, chunk_cells: int = CHUNK_CELLS) -> tuple[slice, ...]:
        """Chunk ``k`` of :meth:`chunks` (its slices), without listing the others."""
        cs = self.chunk_shape(chunk_cells)
        idx = np.unravel_index(k, self.chunk_counts(chunk_cells))
        return tuple(slice(int(i) * c, min(n, (int(i) + 1) * c))
                     for i, c, n in zip(idx, cs, self.shape, strict=True))

    def chunk_lines(self, block: tuple[slice, ...]) -> Iterator[tuple[int, ...]]:
        """The outer indices of the lines of a chunk, in C order."""
        ranges = [range(s.start, s.stop) for s in block[:-1]]
        yield from _product(ranges)

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"axes": [a.to_dict() for a in self.axes], "shape": list(self.shape)}


def _product(ranges: Sequence[range]) -> Iterator[tuple[int, ...]]:
    if not ranges:
        yield ()
        return
    for i in ranges[0]:
        for rest in _product(ranges[1:]):
            yield (i, *rest)
