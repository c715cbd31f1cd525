"""Per-configuration memoisation of a mechanism's systems, within a block.

An analysis asks for the same quantities of one configuration many times (every elimination
screw re-derives its limb's motion, the decision frame and the joint centres).
:func:`by_configuration` marks such a method of :class:`~urdfscrew.mechanism.mechanism.Mechanism`;
inside ``with mech.memoised():`` (:func:`memoised`) each is computed once per configuration and
arguments, outside it every call computes. The methods marked are pure functions of the
configuration, the mechanism (its characteristic length is part of the key) and their
arguments, so the values are those computed without the block; a call that hits the memo does
not update the mechanism's Pinocchio ``data``, which no caller may rely on (``update`` does),
except for a method marked ``refresh=True``, whose hit brings ``data`` to the configuration
as the call would have.

What depends on the mechanism alone (a batch plan, the structure of its graph) is kept on it
by :func:`by_mechanism`, keyed by the mechanism's :func:`fingerprint`: a change to anything it
is made of (its length ``L``, joints, loop joints, base, platform, actuators, mimic table, or a
new Pinocchio model) finds a new entry, and the entries of the old state are dropped.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Callable, Hashable, Iterator

import numpy as np

#: Types a key holds as they are (hashable leaves).
_LEAVES = frozenset((int, float, str, bool, type(None)))


#: What a memo holds for no key.
_MISSING = object()


def _frozen(value: object) -> object:
    """``value`` with its lists (and tuples, ranges) made tuples, recursively: a key part."""
    if isinstance(value, (list, tuple, range)):
        flat = tuple(value)
        try:  # hashable as it is: its items are leaves (or hashable) already
            hash(flat)
        except TypeError:
            return tuple(v if type(v) in _LEAVES else _frozen(v) for v in value)
        return flat
    return value


def _read_only(value: object) -> object:
    """``value`` with its arrays (itself, or the items of a list) made read-only."""
    for v in value if isinstance(value, list) else (value,):
        if isinstance(v, np.ndarray):
            v.setflags(write=False)
    return value


def by_configuration(method: Callable | None = None, *, refresh: bool = False) -> Callable:
    """Memoise ``method(self, state, *args, **kwargs)`` inside :func:`memoised` blocks.

    Args:
        method: the method (``@by_configuration``), or None for ``@by_configuration(...)``.
        refresh: on a hit, run ``self.update(q)`` (a cheap forward pass) so that the
            mechanism's Pinocchio ``data`` is at the configuration, as after a call (for a
            method whose callers read ``data`` after it). Arrays it returns are read-only.
    """
    if method is None:
        return functools.partial(by_configuration, refresh=refresh)

    name = method.__name__

    @functools.wraps(method)
    def wrapper(self, state, *args, **kwargs):
        memo = getattr(self, "_memo", None)
        if memo is None:
            return method(self, state, *args, **kwargs)
        q = getattr(state, "q", state)
        if type(q) is not np.ndarray or q.dtype != np.float64:
            q = np.asarray(q, dtype=float)
        key = (name, q.tobytes(), self.length, _frozen(args),
               tuple(sorted((k, _frozen(v)) for k, v in kwargs.items())) if kwargs else ())
        value = memo.get(key, _MISSING)
        if value is _MISSING:
            value = method(self, state, *args, **kwargs)
            memo[key] = value = _read_only(value) if refresh else value
        elif refresh:  # q is the key's, validated by the call that filled it
            self.update(q if q.ndim == 1 else q.reshape(-1))
        return list(value) if type(value) is list else value

    return wrapper


def fingerprint(mech) -> tuple:
    """What a mechanism is made of, as a key: equal while nothing it depends on changes.

    The identities of its Pinocchio model, data and kinematic graph (replaced, not edited, by
    every change of structure), its length ``L``, base, platform, actuators, loop joints,
    mimic table and the precision its closures are accepted at (``round_off``,
    ``closure_floor``, ``rank_floor``). The model itself is the mechanism's own copy; editing
    it in place (its joint placements) is not seen, as it is not by the graph built from it.
    """
    return (id(mech.model), id(mech.data), id(mech.graph), float(mech.length), mech.base,
            mech.platform, tuple(mech.actuators), tuple(mech.loop_joints),
            tuple(sorted(mech.mimic.items())) if mech.mimic else (),
            getattr(mech, "round_off", None), getattr(mech, "closure_floor", None),
            getattr(mech, "rank_floor", None))


#: The mechanism's attributes of file precision (:mod:`urdfscrew.closure.mounting`), part of
#: its :func:`fingerprint` where it has them.
PRECISION = ("round_off", "closure_floor", "rank_floor")


def by_mechanism(mech, name: str, key: Hashable, build: Callable[[], object]) -> object:
    """``build()``, computed once per mechanism state and ``key``, kept on ``mech``.

    For values that depend only on the mechanism (not on a configuration) and on ``key``
    (e.g. the actuators, a tolerance): they are reused across calls and configurations as long
    as :func:`fingerprint` is unchanged, and dropped when it changes.

    Args:
        mech: the mechanism.
        name: what the value is (part of the key).
        key: the arguments the value depends on besides the mechanism (hashable).
        build: computes the value.
    """
    fp = fingerprint(mech)
    held = getattr(mech, "_by_mechanism", None)
    if held is None or held[0] != fp:
        # the model, data and graph are held with their ids, so no new object takes an id
        held = (fp, (mech.model, mech.data, mech.graph), {})
        mech._by_mechanism = held
    cache = held[2]
    k = (name, key)
    if k not in cache:
        cache[k] = build()
    return cache[k]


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
