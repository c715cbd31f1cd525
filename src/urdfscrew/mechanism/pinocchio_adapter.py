"""The one place where Pinocchio's component order meets the screw layer's.

Pinocchio writes a spatial motion as ``(v ; ω)`` (linear first) and a spatial force as
``(f ; τ)``. The screw layer uses ray coordinates: a twist is ``(ω ; v_O)`` and a wrench
``(f ; m_O)``. So a Motion is reordered and a Force keeps its order. Both must be expressed in
the world frame about the world origin (``pinocchio.ReferenceFrame.WORLD``) for the result to be
a world-frame screw; :func:`twists_from_jacobian` expects such a Jacobian (e.g. ``data.J`` after
``computeJointJacobians``, or ``getFrameJacobian(..., WORLD)``).

No other module reorders components.

The adapter also owns the other side of the Pinocchio boundary: building a model from URDF text
(:func:`model_from_urdf_xml`), with urdfdom's console messages (written by native code on file
descriptor 2, outside Python) captured so that callers can turn them into one-line errors
(:func:`console_errors`); and what a Pinocchio joint is (:func:`joint_kind`: revolute,
prismatic, ... by its class, the one table every module asks).
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
import threading
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ModelError, ScrewError
from ..screws.screw import Screw, check_vector


def twist_from_motion(motion: object) -> Screw:
    """A world-frame ``pinocchio.Motion`` (or a linear-first 6-vector) as a twist Screw."""
    vec = getattr(motion, "vector", motion)
    v = check_vector(vec, 6, "motion (v ; ω)")
    return Screw(v[3:], v[:3])


def motion_vector_from_twist(twist: Screw) -> np.ndarray:
    """Shape (6,): the linear-first ``(v ; ω)`` vector of a twist (for ``pinocchio.Motion``)."""
    return np.concatenate([twist.s0, twist.s])


def wrench_from_force(force: object) -> Screw:
    """A world-frame ``pinocchio.Force`` (or a 6-vector ``(f ; τ)``) as a wrench Screw."""
    vec = getattr(force, "vector", force)
    v = check_vector(vec, 6, "force (f ; τ)")
    return Screw(v[:3], v[3:])


def force_vector_from_wrench(wrench: Screw) -> np.ndarray:
    """Shape (6,): the ``(f ; τ)`` vector of a wrench (for ``pinocchio.Force``)."""
    return np.concatenate([wrench.s, wrench.s0])


def twists_from_jacobian(jacobian: object) -> np.ndarray:
    """Linear-first Jacobian columns to twist rows.

    Args:
        jacobian: array-like (6, n), world frame about the origin, rows ``(v ; ω)``; or a
            batch (N, 6, n).

    Returns:
        shape (n, 6) (or (N, n, 6)): one twist ``(ω ; v_O)`` per column.
    """
    jac = np.asarray(jacobian, dtype=float)
    if jac.ndim not in (2, 3) or jac.shape[-2] != 6:
        raise ScrewError(f"jacobian must have shape (6, n) or (N, 6, n), got {jac.shape}")
    cols = np.swapaxes(jac, -1, -2)
    return np.concatenate([cols[..., 3:], cols[..., :3]], axis=-1)


def jacobian_from_twists(twists: object) -> np.ndarray:
    """Inverse of :func:`twists_from_jacobian`: shape (n, 6) twist rows -> (6, n) linear first."""
    rows = np.asarray(twists, dtype=float)
    if rows.ndim != 2 or rows.shape[1] != 6:
        raise ScrewError(f"twists must have shape (n, 6), got {rows.shape}")
    return np.concatenate([rows[:, 3:], rows[:, :3]], axis=1).T


#: Pinocchio's joint classes with a fixed local axis: type and axis.
_FIXED_AXIS: dict[type, tuple[str, tuple[float, float, float]]] = {
    pin.JointModelRX: ("revolute", (1.0, 0.0, 0.0)),
    pin.JointModelRY: ("revolute", (0.0, 1.0, 0.0)),
    pin.JointModelRZ: ("revolute", (0.0, 0.0, 1.0)),
    pin.JointModelPX: ("prismatic", (1.0, 0.0, 0.0)),
    pin.JointModelPY: ("prismatic", (0.0, 1.0, 0.0)),
    pin.JointModelPZ: ("prismatic", (0.0, 0.0, 1.0)),
}
#: Pinocchio's joint classes that hold their own axis (``.axis``).
_OWN_AXIS: dict[type, str] = {
    pin.JointModelRevoluteUnaligned: "revolute",
    pin.JointModelPrismaticUnaligned: "prismatic",
}
#: The other joint classes urdfscrew can name (continuous joints, nq = 2: cos, sin).
_NO_AXIS: dict[type, str] = {
    pin.JointModelRUBX: "revolute", pin.JointModelRUBY: "revolute",
    pin.JointModelRUBZ: "revolute", pin.JointModelRevoluteUnboundedUnaligned: "revolute",
    pin.JointModelSpherical: "spherical", pin.JointModelSphericalZYX: "spherical",
    pin.JointModelPlanar: "planar", pin.JointModelTranslation: "translation",
    pin.JointModelFreeFlyer: "floating",
}
_NO_AXIS.update({getattr(pin, name): kind for name, kind in (  # not in every Pinocchio 3
    ("JointModelHX", "helical"), ("JointModelHY", "helical"), ("JointModelHZ", "helical"),
    ("JointModelHelicalUnaligned", "helical"), ("JointModelUniversal", "universal"))
    if hasattr(pin, name)})
#: Every type :func:`joint_kind` gives.
JOINT_TYPES = ("revolute", "prismatic", "helical", "spherical", "universal", "planar",
               "translation", "floating", "other")


@dataclass(frozen=True)
class JointKind:
    """What a Pinocchio joint is, in urdfscrew's words.

    Attributes:
        type: one of :data:`JOINT_TYPES` (``"other"``: a joint class not listed here, e.g.
            a composite joint).
        axis: shape (3,), unit, in the joint's frame: the axis of a revolute or prismatic
            joint with one coordinate (nq = 1); None for every other joint (a continuous
            joint's q is ``(cos, sin)``).
    """

    type: str
    axis: tuple[float, float, float] | None = None


def joint_kind(joint: object) -> JointKind:
    """The kind of a Pinocchio joint (``model.joints[j]`` or a concrete ``pin.JointModelXX``).

    Decided by the joint's class (isinstance of Pinocchio's classes, one table), never by
    the spelling of its name: ``JointModelPlanar`` is no prismatic joint.
    """
    concrete = joint.extract() if isinstance(joint, pin.JointModel) else joint
    cls = type(concrete)
    if cls in _FIXED_AXIS:
        kind, axis = _FIXED_AXIS[cls]
        return JointKind(kind, axis)
    if cls in _OWN_AXIS:
        a = np.asarray(concrete.axis, dtype=float).reshape(3)
        a = a / np.linalg.norm(a)
        return JointKind(_OWN_AXIS[cls], (float(a[0]), float(a[1]), float(a[2])))
    return JointKind(_NO_AXIS.get(cls, "other"))


#: The names of the q entries of a joint that takes more than one, by its nq.
_Q_PARTS = {2: ("cos", "sin"), 4: ("qx", "qy", "qz", "qw"),
            7: ("x", "y", "z", "qx", "qy", "qz", "qw")}


def q_names(model: pin.Model) -> list[str]:
    """The name of each entry of Pinocchio's q (shape (nq,)), in order.

    A joint with one coordinate gives its name; one with several its name and the part:
    ``J.cos``, ``J.sin`` (a continuous joint: q holds cos and sin of its angle), ``J.qx`` ..
    ``J.qw`` (a spherical joint's quaternion), ``J.x`` .. ``J.qw`` (a free flyer), else
    ``J.0``, ``J.1``, ...
    """
    names: list[str] = []
    for j in range(1, model.njoints):
        n, name = model.nqs[j], model.names[j]
        if n == 1:
            names.append(name)
        else:
            names += [f"{name}.{p}" for p in _Q_PARTS.get(n, tuple(map(str, range(n))))]
    return names


def model_mimics(model: pin.Model, joints: Sequence[object], source: str
                 ) -> dict[str, tuple[str, float, float]]:
    """The ``<mimic>`` of each described joint, checked against Pinocchio's model.

    Args:
        model: the Pinocchio model built from the description.
        joints: the description's tree joints (``JointSpec``: ``name`` and ``mimic``).
        source: the file or model name, for messages.

    Returns:
        ``{joint: (leader, multiplier, offset)}``.

    Raises:
        ModelError: a mimic joint or its leader that the model has no joint of that name for.
    """
    have = set(model.names)
    out = {}
    for j in joints:
        if j.mimic is None:
            continue
        for name in (j.name, j.mimic[0]):
            if name not in have:
                raise ModelError(f"joint '{j.name}' mimics '{j.mimic[0]}', but the model built"
                                 f" from the file has no joint '{name}'", source)
        out[j.name] = j.mimic
    return out


class _Console:
    text = ""


_CONSOLE_LOCK = threading.Lock()  # fd 2 is process-wide: one capture at a time


@contextlib.contextmanager
def _captured_stderr() -> Iterator[_Console]:
    """Capture what native code writes to file descriptor 2 (urdfdom's console messages)."""
    console = _Console()
    with _CONSOLE_LOCK:
        try:
            sys.stderr.flush()
            saved = os.dup(2)
        except (OSError, ValueError, AttributeError):  # no usable fd 2: nothing to capture
            yield console
            return
        with tempfile.TemporaryFile() as tmp:
            os.dup2(tmp.fileno(), 2)
            try:
                yield console
            finally:
                os.dup2(saved, 2)
                os.close(saved)
                tmp.seek(0)
                console.text = tmp.read().decode("utf-8", "replace")


#: A console line's level marker: ``Error:`` (console_bridge, urdfdom's logger), ``ERROR``,
#: ``[error]``, ``[ERROR] [1700000000.1]:`` ...: the level, then what follows the marker.
_LEVEL = re.compile(r"\s*[\[(]?\s*(?P<level>error|fatal|critical|warning|warn|info|debug)\b"
                    r"\s*[\])]?\s*(?:[\[(][^\])]*[\])]\s*)?[:\-]?\s*(?P<msg>.*)", re.IGNORECASE)
_ERROR_LEVELS = ("error", "fatal", "critical")
#: console_bridge's second line of a message: where in urdfdom's source it was logged.
_LOCATION = re.compile(r"\s*at line \d+ in \S+\s*$", re.IGNORECASE)
#: A line without a level marker that still reports a failure.
_ERROR_WORDS = re.compile(r"\b(error\w*|invalid|fail\w*|could not|cannot|unable|not a valid)\b",
                          re.IGNORECASE)


def console_errors(text: str) -> tuple[str, ...]:
    """The distinct error messages in what urdfdom (and Pinocchio) wrote on the console.

    Decided without relying on one logger's exact format: a line whose level marker says
    error (``Error:``, ``ERROR``, ``[error]``, ``fatal``, ``critical``, in any case, with or
    without a bracketed time stamp) is an error; so is a line without any level marker that
    reports a failure in words (``error``, ``invalid``, ``failed``, ``could not``, ...).
    Warning, info and debug lines are not, nor the ``at line N in FILE`` location lines.

    Args:
        text: the captured console output.

    Returns:
        The messages (marker removed, whitespace collapsed), in order, each once.
    """
    out: list[str] = []
    for line in text.splitlines():
        if not line.strip() or _LOCATION.fullmatch(line):
            continue
        m = _LEVEL.match(line)
        if m is not None:
            if m["level"].lower() not in _ERROR_LEVELS:
                continue
            msg = m["msg"]
        elif _ERROR_WORDS.search(line):
            msg = line
        else:
            continue
        msg = " ".join(msg.split())
        if msg and msg not in out:
            out.append(msg)
    return tuple(out)


@dataclass(frozen=True)
class UrdfBuild:
    """What :func:`model_from_urdf_xml` got from Pinocchio.

    Attributes:
        model: the model, or None when Pinocchio raised.
        failure: Pinocchio's exception message in one line, or None.
        errors: the distinct error messages urdfdom printed (:func:`console_errors`); it
            may build a model anyway.
        console: everything native code wrote on stderr meanwhile.
    """

    model: pin.Model | None
    failure: str | None
    errors: tuple[str, ...]
    console: str


def model_from_urdf_xml(urdf: str) -> UrdfBuild:
    """Build a Pinocchio model from URDF text, capturing urdfdom's console messages."""
    failure = model = None
    with _captured_stderr() as console:
        try:
            model = pin.buildModelFromXML(urdf)
        except Exception as exc:  # Pinocchio raises RuntimeError/ValueError on bad URDF
            failure = " ".join(str(exc).split())
    return UrdfBuild(model, failure, console_errors(console.text), console.text)
