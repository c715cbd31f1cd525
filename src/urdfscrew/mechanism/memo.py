"""Per-configuration memoisation of a mechanism's systems, within a block.

An analysis asks for the same quantities of one configuration many times (every elimination
screw re-derives its limb's motion, the decision frame and the joint centres).
:func:`by_configuration` marks such a method of :class:`~urdfscrew.mechanism.mechanism.Mechanism`;
inside ``with mech.memoised():`` (:func:`memoised`) each is computed once per configuration and
arguments, outside it every call computes. The methods marked are pure functions of the
configuration, the mechanism (its characteristic length is part of the key) and their
arguments, so the values are those computed without the block; a call that hits the memo does
not update the mechanism's Pinocchio ``data``, which no caller may rely on (``update`` does).
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Callable, Iterator

import numpy as np


def _frozen(value: object) -> object:
    if isinstance(value, (list, tuple, range)):
        return tuple(_frozen(v) for v in value)
    return value


def by_configuration(method: Callable) -> Callable:
    """Memoise ``method(self, state, *args, **kwargs)`` inside :func:`memoised` blocks."""

    @functools.wraps(method)
    def wrapper(self, state, *args, **kwargs):
        memo = getattr(self, "_memo", None)
        if memo is None:
            return method(self, state, *args, **kwargs)
        q = np.asarray(getattr(state, "q", state), dtype=float)
        key = (method.__name__, q.tobytes(), self.length, _frozen(args),
               tuple(sorted((k, _frozen(v)) for k, v in kwargs.items())))
        if key not in memo:
            memo[key] = method(self, state, *args, **kwargs)
        value = memo[key]
        return list(value) if isinstance(value, list) else value

    return wrapper


@contextlib.contextmanager
def memoised(mech) -> Iterator[None]:
    """A block in which ``mech``'s :func:`by_configuration` methods compute once (nestable)."""
    outer = getattr(mech, "_memo", None) is not None
    if not outer:
        mech._memo = {}
    try:
        yield
    finally:
        if not outer:
            mech._memo = None
