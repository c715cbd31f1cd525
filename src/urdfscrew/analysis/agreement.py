"""Whether two analyses agree: the same decisions, their numbers equal to round-off.

A speed-up that decides on the same matrix built another way (the joint screws of Pinocchio's
forward kinematics rather than the batched one's), or takes a null space from a smaller
decomposition than the one it replaces, changes the numbers of a result by round-off only, and
none of its decisions. :func:`differences` checks exactly that on two JSON-ready results
(:meth:`urdfscrew.analysis.mechanism_analysis.Analysis.to_dict`, or any nest of dicts and
lists):

- every key, list length, string (texts, kinds, names), bool (flags), int (orders, counts)
  and None must be equal (two NaN floats are equal too);
- a float is compared with the size of the vector it belongs to: a list of numbers is one
  vector (a screw's Plücker coordinates, a point, singular values, a Jacobian's row), and
  ``|x − y| ≤ rtol · max(1, largest |entry| of both)``; a float outside such a list
  against ``max(1, |x|, |y|)``. The floor of 1 is the size of the unit-free numbers (indices,
  unit directions) and, in the normalised frame, of a length: a coordinate of round-off size
  inside a vector of size ~1 is round-off of that vector, not a relative change of itself.
"""

from __future__ import annotations

import math
from numbers import Real

#: The default relative tolerance of :func:`differences`. Round-off of the inputs (~1e-16)
#: reaches a result amplified by its condition: the largest differences seen between the
#: shortcuts of ``analyse`` and the computations they replace are ~1e-12, in the axis point
#: and pitch of a screw that is nearly a pure translation (a 3-UPU output twist of pitch
#: 80 L through a point 900 L away); most numbers agree to ~1e-15.
ROUND_OFF = 1e-11


def _is_float(x: object) -> bool:
    return isinstance(x, float)


def _numbers(x: object) -> bool:
    return isinstance(x, (list, tuple)) and bool(x) and all(
        isinstance(v, Real) and not isinstance(v, bool) for v in x)


def differences(a: object, b: object, rtol: float = ROUND_OFF, path: str = "") -> list[str]:
    """Where ``a`` and ``b`` differ beyond round-off (module docstring); empty when they agree.

    Args:
        a, b: JSON-ready values (dicts, lists, strings, numbers, bools, None).
        rtol: the relative tolerance of floats.
        path: the name of ``a`` in the messages.

    Returns:
        One line per difference: the path (``key.key[index]``) and both values.
    """
    out: list[str] = []
    _compare(a, b, rtol, path or "result", None, out)
    return out


def largest_difference(a: object, b: object) -> float:
    """The largest relative difference of their floats, as :func:`differences` measures it.

    0 for equal values; the structure and the other values are not checked (use
    :func:`differences`).
    """
    worst = [0.0]

    def walk(x: object, y: object, scale: float | None) -> None:
        if _is_float(x) and isinstance(y, float) and math.isfinite(x - y):
            ref = scale if scale is not None else max(1.0, abs(x), abs(y))
            worst[0] = max(worst[0], abs(x - y) / ref)
        elif isinstance(x, dict) and isinstance(y, dict):
            for k in x.keys() & y.keys():
                walk(x[k], y[k], None)
        elif isinstance(x, (list, tuple)) and isinstance(y, (list, tuple)) and len(x) == len(y):
            s = _vector_scale(x, y)
            for u, v in zip(x, y, strict=True):
                walk(u, v, s)

    walk(a, b, None)
    return worst[0]


def _vector_scale(x: list, y: list) -> float | None:
    """The scale of a list of numbers (module docstring); None for any other list."""
    if not (_numbers(x) and _numbers(y)):
        return None
    finite = [abs(float(v)) for v in (*x, *y) if math.isfinite(v)]
    return max(1.0, *finite)


def _compare(x: object, y: object, rtol: float, path: str, scale: float | None,
             out: list[str]) -> None:
    if _is_float(x) or _is_float(y):
        if not (isinstance(x, float) and isinstance(y, float)):
            out.append(f"{path}: {x!r} != {y!r}")
            return
        if x == y or (math.isnan(x) and math.isnan(y)):
            return
        ref = scale if scale is not None else max(1.0, abs(x), abs(y))
        if not abs(x - y) <= rtol * ref:
            out.append(f"{path}: {x!r} != {y!r} (difference {abs(x - y) / ref:.1e} of"
                       f" {ref:.3g})")
        return
    if type(x) is not type(y):
        out.append(f"{path}: {x!r} != {y!r}")
        return
    if isinstance(x, dict):
        if x.keys() != y.keys():
            out.append(f"{path}: keys {sorted(map(str, x.keys() ^ y.keys()))} in one only")
            return
        for k in x:
            _compare(x[k], y[k], rtol, f"{path}.{k}", None, out)
    elif isinstance(x, (list, tuple)):
        if len(x) != len(y):
            out.append(f"{path}: {len(x)} items != {len(y)}")
            return
        s = _vector_scale(x, y)
        for i, (u, v) in enumerate(zip(x, y, strict=True)):
            _compare(u, v, rtol, f"{path}[{i}]", s, out)
    elif x != y:
        out.append(f"{path}: {x!r} != {y!r}")
