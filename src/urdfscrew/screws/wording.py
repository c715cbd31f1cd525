"""Screws and screw systems in words: the seed's geometric language.

A ``role`` says what a screw stands for: ``"twist"`` (a line is a rotation, a couple a
translation), ``"wrench"`` (a line is a force, a couple a pure moment) or None (plain
"line vector" / "couple vector"). Numbers are printed with 4 significant digits, lengths in the
model's units; a length below the decision tolerance × L (``tol * length``: round-off, not
geometry) prints as 0, and a unit component (a direction) below ``tol``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ScrewError
from .interpretation import common_point
from .rank_decisions import DEFAULT_TOL
from .screw import Screw

if TYPE_CHECKING:
    from .systems import ScrewSystem

_WORDS = {
    None: {
        "line": "line vector",
        "couple": "couple vector",
        "screw": "screw",
        "lines": "lines",
        "couples": "couples",
    },
    "twist": {
        "line": "rotation",
        "couple": "translation",
        "screw": "screw motion",
        "lines": "rotations",
        "couples": "translations",
    },
    "wrench": {
        "line": "force",
        "couple": "moment",
        "screw": "wrench",
        "lines": "forces",
        "couples": "moments",
    },
}


def _words(role: str | None) -> dict[str, str]:
    if role not in _WORDS:
        raise ScrewError(f"role must be 'twist', 'wrench' or None, got {role!r}")
    return _WORDS[role]


def counted(n: int, noun: str, plural: str | None = None) -> str:
    """``"1 limb"``, ``"3 limbs"``: ``n`` and the noun in the number it takes."""
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"


def fmt_num(x: float, floor: float = 5e-13) -> str:
    """A number with 4 significant digits, without '-0'; ``|x| < floor`` prints as 0."""
    if abs(x) < floor:
        x = 0.0
    s = f"{x:.4g}"
    return "0" if s in ("-0", "0") else s


def fmt_vec(v: object, floor: float = 0.0) -> str:
    """A 3-vector as ``(a, b, c)``, each with 4 significant digits.

    Components below ``1e-9`` of the largest, or below ``floor`` (absolute, e.g. the decision
    tolerance × L for a point), print as 0.
    """
    arr = np.asarray(v, dtype=float)
    scale = max(1e-300, float(np.abs(arr).max(initial=0.0)))
    arr = np.where(np.abs(arr) < max(1e-9 * scale, floor), 0.0, arr)
    return "(" + ", ".join(fmt_num(float(x)) for x in arr) + ")"


def _nice_direction(d: np.ndarray) -> np.ndarray:
    """Flip a unit direction so its largest component is positive (only for unsigned axes)."""
    i = int(np.argmax(np.abs(d)))
    return d if d[i] >= 0 else -d


def describe_screw(
    sc: Screw, role: str | None = None, length: float = 1.0, reference: object | None = None,
    tol: float = DEFAULT_TOL,
) -> str:
    """One sentence describing ``sc``.

    For example "force along the line through (0, 0, 1) with direction (1, 0, 0)".

    Args:
        sc: the screw.
        role: "twist", "wrench" or None.
        length: characteristic length for the kind decision.
        reference: the described point is the axis point nearest to it (default: the origin).
        tol: the decision tolerance: point coordinates and a pitch below ``tol * length``, and
            direction components below ``tol``, print as 0 (round-off, not geometry).
    """
    w = _words(role)
    kind = sc.classify(length=length)
    if kind == "couple":
        return f"{w['couple']} along {fmt_vec(sc.direction, tol)}"
    p = sc.point if reference is None else sc.point_nearest(reference)
    prep = "about" if role == "twist" else "along"
    floor = tol * length
    text = (f"{w[kind]} {prep} the line through {fmt_vec(p, floor)} with direction"
            f" {fmt_vec(sc.direction, tol)}")
    if kind == "screw":
        text += f", pitch {fmt_num(sc.pitch, floor)}"
    return text


def screw_to_dict(sc: Screw, role: str | None = None, length: float = 1.0) -> dict:
    """JSON-ready screw: kind, direction, point, pitch, plucker (ray coordinates), text."""
    kind = sc.classify(length=length)
    return {
        "kind": kind,
        "direction": sc.direction.tolist(),
        "point": None if kind == "couple" else sc.point.tolist(),
        "pitch": None if kind == "couple" else (0.0 if kind == "line" else sc.pitch),
        "plucker": sc.vector.tolist(),
        "text": describe_screw(sc, role, length),
    }


def _common_point(system: ScrewSystem) -> np.ndarray | None:
    """A point P (normalised frame) with S = {lines through P} ⊕ (S ∩ couples), or None."""
    basis = system.interpretable_basis()
    kinds = system.kinds()
    rows = system.scale.normalise(np.array([b.vector for b in basis]))
    is_couple = np.array([k == "couple" for k in kinds])
    cdirs = rows[is_couple][:, 3:]
    if cdirs.shape[0]:
        cdirs = cdirs / np.linalg.norm(cdirs, axis=1)[:, None]
    return common_point(rows[~is_couple], cdirs, system.tol)


def _couple_phrase(dirs: np.ndarray, w: dict[str, str]) -> str:
    t = dirs.shape[0]
    if t == 3:
        return f"all {w['couples']}"
    if t == 2:
        n = _nice_direction(np.cross(dirs[0], dirs[1]) / np.linalg.norm(np.cross(dirs[0], dirs[1])))
        return f"all {w['couples']} perpendicular to {fmt_vec(n)}"
    return f"{w['couples']} along {fmt_vec(_nice_direction(dirs[0]))}"


def name_system(system: ScrewSystem, role: str | None = None, _depth: int = 0) -> str:
    """A name for the whole system, e.g. "all forces through (0, 0, 0)".

    Named cases: the zero and the full system; couples only; lines through a common point
    (a single line, a planar pencil, a bundle), possibly with couples; lines of one direction
    with couples (e.g. planar motion). Other systems are named by their reciprocal when that
    has a name, else by their order and counts.
    """
    w = _words(role)
    k, t, r = system.order, system.translations, system.rotations
    if k == 0:
        return "nothing (the zero system)"
    if k == 6:
        return f"all {w['lines']} and {w['couples']} (every screw)"
    basis = system.interpretable_basis()
    kinds = system.kinds()
    if k == 1:
        return describe_screw(basis[0], role, system.scale.length, tol=system.tol)
    cdirs = np.array([b.direction for b, kd in zip(basis, kinds, strict=True) if kd == "couple"])
    parts = []
    point = _common_point(system) if r else None
    if r:
        if point is not None:
            c = np.asarray(system.scale.centre)
            pw = point * system.scale.length + c
            floor = system.tol * system.scale.length
            if r == 3:
                parts.append(f"{_every(role, w)} through {fmt_vec(pw, floor)}")
            elif r == 2:
                dirs = [b.direction for b, kd in zip(basis, kinds, strict=True) if kd != "couple"]
                n = np.cross(dirs[0], dirs[1])
                n = _nice_direction(n / np.linalg.norm(n))
                normal = [i for i, c in enumerate(cdirs) if t == 1 and abs(float(c @ n)) > 0.999]
                if normal:
                    # A pencil plus the couple normal to its plane: every line of the plane.
                    parts.append(f"{_every(role, w)} in the plane through {fmt_vec(pw, floor)} "
                                 f"normal to {fmt_vec(n)}")
                    cdirs = np.delete(cdirs, normal[0], axis=0)
                else:
                    parts.append(
                        f"the planar pencil of {w['lines']} through {fmt_vec(pw, floor)} "
                        f"in the plane normal to {fmt_vec(n)}"
                    )
            else:
                d = next(b for b, kd in zip(basis, kinds, strict=True) if kd != "couple")
                noun = w["line"]
                if t == 2 and abs(float(np.cross(cdirs[0], cdirs[1]) @ d.direction)) > 0.999:
                    dd = fmt_vec(_nice_direction(d.direction))
                    parts.append(f"{_every(role, w)} parallel to {dd}")
                else:
                    dd = fmt_vec(_nice_direction(d.direction))
                    prep = "about" if role == "twist" else "along"
                    parts.append(
                        f"{noun} {prep} the line through {fmt_vec(pw, floor)} with direction"
                        f" {dd}"
                    )
        elif _depth == 0:
            return f"reciprocal to: {name_system(system.reciprocal(), _flip(role), 1)}"
        else:
            return f"a {k}-system ({t} {w['couples']}, {r} independent directions)"
    if cdirs.shape[0]:
        parts.append(_couple_phrase(cdirs, w))
    return ", with ".join(parts) if len(parts) > 1 else parts[0]


def _every(role: str | None, w: dict[str, str]) -> str:
    """"all forces", "rotations about all lines" or "all lines": a family of lines."""
    return "rotations about all lines" if role == "twist" else f"all {w['lines']}"


def _flip(role: str | None) -> str | None:
    return {"twist": "wrench", "wrench": "twist"}.get(role) if role else None


def pitch_text(h: float) -> str:
    """``"∞"`` for an infinite pitch, else the number."""
    return "∞" if math.isinf(h) else fmt_num(h)
