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
descriptor 2, outside Python) captured so that callers can turn them into one-line errors.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import threading
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ScrewError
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


def _console_errors(text: str) -> tuple[str, ...]:
    """The distinct messages of urdfdom's ``Error:`` lines (without their ``at line`` lines)."""
    out: list[str] = []
    for line in text.splitlines():
        msg = line.strip()
        if msg.startswith("Error:"):
            msg = " ".join(msg[len("Error:"):].split())
            if msg and msg not in out:
                out.append(msg)
    return tuple(out)


@dataclass(frozen=True)
class UrdfBuild:
    """What :func:`model_from_urdf_xml` got from Pinocchio.

    Attributes:
        model: the model, or None when Pinocchio raised.
        failure: Pinocchio's exception message in one line, or None.
        errors: urdfdom's distinct ``Error:`` messages (it may build a model anyway).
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
    return UrdfBuild(model, failure, _console_errors(console.text), console.text)
