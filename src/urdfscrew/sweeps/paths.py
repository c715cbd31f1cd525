"""Paths to sweep: samples of platform poses, actuator values or configurations.

A :class:`Path` holds increasing samples ``t`` with, per sample, the values of one of three
kinds (between samples values are interpolated linearly):

- ``"pose"``: the platform pose ``x y z roll pitch yaw`` (position in length units; URDF
  roll-pitch-yaw in radians, about the fixed x, y, z axes: ``R = Rz(yaw) Ry(pitch) Rx(roll)``,
  the convention of :func:`urdfscrew.mechanism.poses.pose_se3`), or a *named* pose: only the
  coordinates the path's columns name (free coordinates of the platform), the free coordinates
  it does not name held at their value in the starting configuration (:meth:`Path.holding`,
  which :func:`~urdfscrew.sweeps.sweeping.sweep` applies with the values its first sample held),
  the others following the motion (:func:`urdfscrew.closure.assembly.assemble`);
- ``"actuators"``: the values of the actuated joints, in order: the joints named by the path's
  columns, or, when it names none (``columns=None``), the mechanism's actuators (those given
  to :func:`~urdfscrew.sweeps.sweeping.sweep`, else the model's ``<actuator>`` elements), resolved
  at sweep time by :meth:`Path.for_actuators`;
- ``"q"``: full Pinocchio configurations (``nq`` values each, columns ``q0, q1, ...``).

:func:`linear_path` makes a straight path, :func:`read_trajectory` reads one from CSV.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..errors import UsageError
from ..formats.models import input_file_problem
from ..mechanism.mechanism import Configuration, Mechanism

#: Largest number of intervals of a linear path.
MAX_STEPS = 10_000_000
POSE_COLUMNS = ("x", "y", "z", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class Path:
    """Samples of a path (the three kinds: module docstring).

    Attributes:
        kind: "pose" (``x y z roll pitch yaw``: URDF roll-pitch-yaw about the fixed axes, or
            some of them, named by ``columns``), "actuators" (the values of the actuated joints,
            in order) or "q" (full Pinocchio configurations).
        t: shape (N,), increasing parameter values.
        values: shape (N, m): poses (m = 6, or the named coordinates), actuator values, or q
            (m = nq).
        columns: names of the value columns: the pose names (all six, or the coordinates of a
            named pose), the actuated joints, or ``q0, q1, ...``. Default None: the six pose
            names or ``q0..`` for those kinds; for an
            actuator path it stays None, meaning "the mechanism's actuators, in order",
            resolved by :meth:`for_actuators` (which :func:`~urdfscrew.sweeps.sweeping.sweep`
            calls).
        held: of a pose path's columns, those added by :meth:`holding` (constant: the
            free coordinates a named pose does not name, held at the starting configuration's
            values); empty otherwise.

    Raises:
        UsageError: unknown kind, fewer than 2 samples, non-finite values, ``t`` not strictly
            increasing, a pose path without 6 values or named coordinates, or columns not
            matching the values.
    """

    kind: str
    t: np.ndarray
    values: np.ndarray
    columns: tuple[str, ...] | None = None
    held: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in ("pose", "actuators", "q"):
            raise UsageError(f"path kind must be pose, actuators or q, got {self.kind!r}")
        t = np.asarray(self.t, dtype=float)
        v = np.asarray(self.values, dtype=float).reshape(t.size, -1)
        if t.size < 2:
            raise UsageError("a path needs at least 2 samples")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            raise UsageError("path values must be finite (no NaN or inf)")
        if np.any(np.diff(t) <= 0):
            raise UsageError("path parameter t must be strictly increasing")
        m = v.shape[1]
        if self.kind == "pose" and m != 6 and self.columns is None:
            raise UsageError(f"a pose path needs 6 values per sample ({' '.join(POSE_COLUMNS)}),"
                             f" or named coordinates (columns=), got {m}")
        if self.kind == "pose" and self.columns is not None:
            names = [str(c) for c in self.columns]
            bad = [c for c in names if c not in POSE_COLUMNS]
            if bad or not names or len(set(names)) < len(names):
                raise UsageError(f"the columns of a pose path must be distinct pose coordinates"
                                 f" ({' '.join(POSE_COLUMNS)}), got {', '.join(names) or 'none'}")
        cols = self.columns
        if cols is None and self.kind == "pose":
            cols = POSE_COLUMNS
        elif cols is None and self.kind == "q":
            cols = tuple(f"q{i}" for i in range(m))
        elif cols is not None:
            cols = tuple(str(c) for c in cols)
            if len(cols) != m:
                raise UsageError(f"the path has {m} values per sample but {len(cols)} column"
                                 f" names ({', '.join(cols) or 'none'})")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "columns", cols)

    @property
    def named(self) -> bool:
        """True for a pose path naming fewer than six coordinates (the others follow)."""
        return self.kind == "pose" and len(self.columns) < 6

    @property
    def given(self) -> tuple[str, ...]:
        """A pose path's columns other than the :attr:`held` ones (the coordinates named)."""
        return tuple(c for c in self.columns if c not in self.held)

    def holding(self, held: Mapping[str, float]) -> Path:
        """This named pose path with the coordinates ``held`` added as constant columns.

        Args:
            held: pose coordinate name to value (length units, radians): the free coordinates
                the path does not name, at their value in the starting configuration
                (:attr:`~urdfscrew.mechanism.configuration.Configuration.pose_held` of the
                first sample).

        Returns:
            The path with the columns in ``x y z roll pitch yaw`` order and :attr:`held` set;
            this path when it is not a named pose path or ``held`` adds nothing.

        Raises:
            UsageError: a name that is not a pose coordinate.
        """
        extra = {str(k): float(v) for k, v in held.items() if str(k) not in self.columns}
        if not self.named or not extra:
            return self
        bad = [k for k in extra if k not in POSE_COLUMNS]
        if bad:
            raise UsageError(f"cannot hold '{bad[0]}': the pose coordinates are"
                             f" {' '.join(POSE_COLUMNS)}")
        cols = tuple(c for c in POSE_COLUMNS if c in self.columns or c in extra)
        values = np.column_stack([self.values[:, self.columns.index(c)] if c in self.columns
                                  else np.full(self.t.size, extra[c]) for c in cols])
        return Path(self.kind, self.t, values, cols, tuple(sorted(
            set(self.held) | set(extra), key=POSE_COLUMNS.index)))

    def pose(self, values: np.ndarray) -> object:
        """The pose of one sample's ``values`` (a pose path): six numbers, or named."""
        if not self.named:
            named = dict(zip(self.columns, values, strict=True))
            return np.array([named[c] for c in POSE_COLUMNS])
        return {c: float(v) for c, v in zip(self.columns, values, strict=True)}

    def for_actuators(self, actuators: Sequence[str]) -> Path:
        """This path with its actuator columns resolved: the ``actuators``, in order.

        A pose or q path, or an actuator path whose columns are given, is returned unchanged.

        Raises:
            UsageError: the number of values per sample is not the number of actuators.
        """
        if self.kind != "actuators" or self.columns is not None:
            return self
        acts = tuple(actuators)
        m = self.values.shape[1]
        if m != len(acts):
            named = (f"{len(acts)} actuators ({', '.join(acts)})" if acts
                     else "no actuators")
            raise UsageError(f"the actuator path has {m} value{'s' if m != 1 else ''} per"
                             f" sample but the mechanism has {named}; give one value per"
                             " actuator, in that order, or name the joints with columns=")
        return replace(self, columns=acts)

    def at(self, t: float) -> np.ndarray:
        """Values at parameter ``t`` (linear interpolation; clamped to the ends)."""
        ts = self.t
        i = int(np.searchsorted(ts, t, side="right")) - 1
        if i < 0:
            return self.values[0].copy()
        if i >= ts.size - 1:
            return self.values[-1].copy()
        if t == ts[i]:
            return self.values[i].copy()
        w = (t - ts[i]) / (ts[i + 1] - ts[i])
        return (1.0 - w) * self.values[i] + w * self.values[i + 1]


def linear_path(kind: str, start: Sequence[float] | Mapping[str, float],
                end: Sequence[float] | Mapping[str, float], steps: int = 50,
                columns: Sequence[str] | None = None) -> Path:
    """``steps + 1`` samples from ``start`` to ``end``, ``t`` from 0 to 1.

    Args:
        kind: what ``start`` and ``end`` hold:
            ``"pose"``: the platform pose ``x y z roll pitch yaw`` (URDF roll-pitch-yaw in
            radians about the fixed x, y, z axes);
            ``"actuators"``: the values of the actuated joints, in order;
            ``"q"``: full Pinocchio configurations (``nq`` values).
        start, end: the two ends (the same number of values), or two mappings of the same
            names to values (the names are then the columns: e.g. a named pose
            ``{"z": 0.35, "roll": 0.0}``: the free coordinates not named are held at their
            starting values, the others follow the motion).
        steps: the number of intervals (1 to :data:`MAX_STEPS`).
        columns: names of the values. For an actuator path, the joints they drive; default:
            the mechanism's actuators in order (those given to
            :func:`~urdfscrew.sweeps.sweeping.sweep`, else the model's), resolved at sweep time,
            where a count that does not match is a :class:`~urdfscrew.errors.UsageError`. Pose and q
            paths need none.

    Raises:
        UsageError: mismatched ends, steps out of range, or columns not matching the values.
    """
    if isinstance(start, Mapping) or isinstance(end, Mapping):
        if not (isinstance(start, Mapping) and isinstance(end, Mapping)) or set(start) != set(
                end):
            raise UsageError("give both ends as numbers, or both as mappings of the same names")
        names = [c for c in POSE_COLUMNS if c in start] if kind == "pose" and set(
            start) <= set(POSE_COLUMNS) else list(start)
        start, end, columns = [start[c] for c in names], [end[c] for c in names], names
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    if a.shape != b.shape:
        raise UsageError(f"start has {a.size} values and end {b.size}; they must match")
    if int(steps) < 1:
        raise UsageError(f"steps must be at least 1, got {steps}")
    if int(steps) > MAX_STEPS:
        raise UsageError(f"steps must be at most {MAX_STEPS:,}, got {steps}; sweep longer paths"
                         " as several paths or a --trajectory file")
    t = np.linspace(0.0, 1.0, int(steps) + 1)
    cols = None if columns is None else tuple(columns)
    return Path(kind, t, a[None, :] + t[:, None] * (b - a)[None, :], cols)


def read_trajectory(path: str, mech: Mechanism, actuators: Sequence[str]) -> Path:
    """A CSV with a header: ``t`` plus pose columns, actuator columns, or q columns.

    Pose columns are ``x,y,z,roll,pitch,yaw``, or some of them (a named pose: the others
    follow the motion or, when free, are held at their starting values, e.g.
    ``t,z,roll,pitch``); actuator columns are named by joint; q columns
    are ``q0, q1, ...`` (all of them). Every row holds one number per header column (blank
    rows are skipped).

    Raises:
        UsageError: unreadable file, missing ``t``, unknown or mixed columns, a row with more
            or fewer values than the header has columns (named by its line), bad numbers.
    """
    problem = input_file_problem(path, "a CSV file")
    if problem is not None:  # a device or pipe could be read forever
        raise UsageError(f"{path}: the trajectory {problem}")
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.reader(fh)
            numbered = [(reader.line_num, row) for row in reader]  # the line each row ends on
    except OSError as exc:
        raise UsageError(f"{path}: cannot read the trajectory: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise UsageError(f"{path}: not a text CSV file") from None
    rows = [row for _, row in numbered]
    if len(rows) < 3:
        raise UsageError(f"{path}: a trajectory needs a header and at least 2 rows")
    header = [h.strip() for h in rows[0]]
    if "t" not in header:
        raise UsageError(f"{path}: the header needs a 't' column, got {', '.join(header)}")
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise UsageError(f"{path}: column '{dup[0]}' appears more than once in the header")
    cols = [h for h in header if h != "t"]
    if set(cols) == set(POSE_COLUMNS):
        kind, order = "pose", list(POSE_COLUMNS)
    elif cols and set(cols) <= set(POSE_COLUMNS) and not set(cols) <= set(mech.free_joints):
        kind, order = "pose", [c for c in POSE_COLUMNS if c in cols]
    elif cols and set(cols) <= set(mech.free_joints):
        kind, order = "actuators", cols
    elif cols == [f"q{i}" for i in range(mech.model.nq)]:
        kind, order = "q", cols
    else:
        nq = mech.model.nq
        raise UsageError(f"{path}: columns {', '.join(cols)} are neither pose coordinates"
                         f" ({','.join(POSE_COLUMNS)} or some of them), joint names, nor"
                         f" q0..q{nq - 1} (all {nq} of them)")
    idx = [header.index(c) for c in ["t", *order]]
    data = []
    for k, row in numbered[1:]:
        if not any(cell.strip() for cell in row):
            continue
        if len(row) != len(header):  # a value too many was dropped, one too few misread
            raise UsageError(f"{path}: line {k}: {len(row)} value{'s' if len(row) != 1 else ''}"
                             f" for the {len(header)} columns of the header; expected one"
                             " number per column")
        try:
            data.append([float(row[i]) for i in idx])
        except (ValueError, IndexError):
            raise UsageError(f"{path}: line {k}: expected {len(idx)} numbers") from None
    arr = np.array(data).reshape(-1, len(idx))
    try:
        return Path(kind, arr[:, 0], arr[:, 1:], tuple(order))
    except UsageError as exc:
        raise UsageError(f"{path}: {exc}") from None


def assemble_at(mech: Mechanism, path: Path, t: float, guess: np.ndarray,
                continuation: bool = False) -> Configuration:
    """The configuration at parameter ``t``, assembled from ``guess`` (shape (nq,)).

    A pose path drives the platform to the pose (with ``continuation``, along a path from the
    guess when Newton alone does not get there: :func:`urdfscrew.closure.assembly.assemble`), an
    actuator path holds the actuators (an actuator path without columns: the model's actuators,
    see :meth:`Path.for_actuators`), a q path closes the loops from its q.

    Raises:
        AssemblyError: when it cannot be assembled.
        UsageError: an actuator path without columns whose count is not the model's actuators'.
    """
    v = path.at(t)
    if path.kind == "pose":
        return mech.assemble(q=guess, pose=path.pose(v), continuation=continuation)
    if path.kind == "actuators":
        path = path.for_actuators(mech.actuators)
        return mech.assemble(q=guess, actuators=dict(zip(path.columns, v, strict=True)))
    return mech.assemble(q=v)
