"""The series a sweep writes: their names, their types, and the streamed CSV file.

A sweep's series (:data:`SERIES`, and any added later: transmission indices, efforts) are
float arrays with NaN where a sample failed while they are computed; :func:`typed_series` gives
each its own type (counts ``int64``, flags ``bool``, masked where a sample failed), and
:class:`SeriesCsv` writes them as chunks arrive, with the actuator values and the platform pose
before them.
"""

from __future__ import annotations

import contextlib
import csv
from collections.abc import Sequence

import numpy as np

from ..errors import UsageError

SERIES = ("dof", "translations", "rotations", "constraint_order", "locked_dof", "lie_closed",
          "index_inverse", "index_direct", "index_constraint", "inverse", "direct", "constraint",
          "underactuated")



#: The platform pose columns of a sweep's CSV, before the series (the pose convention).
POSE_SERIES = ("x", "y", "z", "roll", "pitch", "yaw", "pose_deviation")

#: Series that count (ints) and flags (bools). Every other series, in :data:`SERIES` or added
#: by a later module (an index, a transmission ratio), is a float: NaN where a sample failed.
COUNT_SERIES = ("dof", "translations", "rotations", "constraint_order", "locked_dof")
FLAG_SERIES = ("lie_closed", "inverse", "direct", "constraint", "underactuated")


def series_kind(name: str) -> str:
    """``"count"`` (int), ``"flag"`` (bool) or ``"float"``: the type of a series by its name."""
    return "count" if name in COUNT_SERIES else "flag" if name in FLAG_SERIES else "float"


def typed_series(name: str, values: np.ndarray) -> np.ndarray:
    """A series (shape (N,), floats with NaN where a sample failed) in its own type.

    Counts become ``int64`` and flags ``bool`` masked arrays (:class:`numpy.ma.MaskedArray`,
    masked where a sample failed: ``tolist()`` gives None there); floats stay as they are.
    """
    kind = series_kind(name)
    v = np.ma.filled(np.ma.asarray(values, dtype=float), np.nan)
    if kind == "float":
        return v
    bad = np.isnan(v)
    return np.ma.MaskedArray(np.where(bad, 0, v).astype(np.int64 if kind == "count" else bool),
                             mask=bad)


def csv_cells(name: str, values: np.ndarray) -> list[str]:
    """The CSV text of one series: ints, ``true``/``false``, or floats (exact ``repr``).

    A failed sample is an empty cell in a count or flag column, ``nan`` in a float column.
    """
    v = np.ma.filled(np.ma.asarray(values, dtype=float), np.nan)
    kind = series_kind(name)
    if kind == "float":
        return [repr(float(x)) for x in v]
    if kind == "count":
        return ["" if np.isnan(x) else str(int(x)) for x in v]
    return ["" if np.isnan(x) else ("true" if x else "false") for x in v]


def actuator_columns(actuators: Sequence[str], series: Sequence[str] = SERIES
                     ) -> tuple[str, ...]:
    """The CSV columns of the actuator values: the joint names.

    A joint name that is already a column (``t``, ``x``, ``dof``, ...) is written
    ``NAME (joint)``.
    """
    taken = {"t", *POSE_SERIES, *series}
    return tuple(f"{a} (joint)" if a in taken else a for a in actuators)


def commanded(kind: str, columns: Sequence[str] | None, values: np.ndarray | None,
              actuators: Sequence[str], ok: np.ndarray, poses: np.ndarray,
              actuator_values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A CSV's poses (n, 6) and actuator values (n, actuators), failed rows as commanded.

    A failed sample's (``ok`` False) are filled with what the path commanded there.
    ``kind``, ``columns``, ``values`` (n, m): the path's kind, value columns and values at
    these rows. An actuator path gives its actuators' values, a pose path the coordinates it
    names (all six, or a named pose path's); the others stay NaN.
    """
    poses = np.array(poses, dtype=float)
    acts = np.array(actuator_values, dtype=float).reshape(len(ok), len(actuators))
    if values is None or ok.all():
        return poses, acts
    values = np.asarray(values, dtype=float).reshape(len(ok), -1)
    bad = ~np.asarray(ok, bool)
    if kind == "actuators":
        cols = list(columns) if columns else list(actuators)  # none named: the actuators
        for j, a in enumerate(actuators):
            if a in cols and values.shape[1] == len(cols):
                acts[bad, j] = values[bad, cols.index(a)]
    elif kind == "pose":
        names = ("x", "y", "z", "roll", "pitch", "yaw")
        cols = list(columns) if columns else list(names)
        for k, c in enumerate(cols):
            if c in names and k < values.shape[1]:
                poses[bad, names.index(c)] = values[bad, k]
    return poses, acts


class SeriesCsv:
    """A CSV file of sweep series, written as chunks arrive.

    Columns: ``t``; the value of each actuator, named after its joint (rad or length units:
    :func:`actuator_columns`); the platform pose ``x y z roll pitch yaw`` (length units, URDF
    roll-pitch-yaw in radians) and ``pose_deviation`` (NaN where a sample failed, or for a
    path that is not a pose path) (:data:`POSE_SERIES`); then every series of ``series``
    (default :data:`SERIES`) in its type: counts as ints, flags as ``true``/``false`` (empty
    where a sample failed), indices as floats (:func:`csv_cells`); last ``assembled``
    (``true``/``false``). A failed sample's row keeps the values the path commanded (the
    actuator values of an actuator path, the pose coordinates a pose path gives), NaN elsewhere.

    Use as a context manager; :meth:`write` appends rows. The header is written through at
    once, so that a file that cannot be written (a full disk, ``/dev/full``) is refused before
    any row is computed.

    Raises:
        UsageError: the file cannot be written (opening, writing or closing it).
    """

    def __init__(self, path: str, actuators: Sequence[str] = (),
                 series: Sequence[str] = SERIES) -> None:
        self.path = path
        self.actuators, self.series = tuple(actuators), tuple(series)
        try:
            self.fh = open(path, "w", newline="", encoding="utf-8")  # noqa: SIM115
        except OSError as exc:
            raise UsageError(f"{path}: cannot write the CSV: {exc.strerror}") from None
        self.w = csv.writer(self.fh)
        with self._writing():
            self.w.writerow(["t", *actuator_columns(self.actuators, self.series),
                             *POSE_SERIES, *self.series, "assembled"])
            self.fh.flush()

    @contextlib.contextmanager
    def _writing(self):
        try:
            yield
        except OSError as exc:
            with contextlib.suppress(OSError):
                self.fh.close()
            raise UsageError(f"{self.path}: cannot write the CSV: {exc.strerror or exc}"
                             ) from None

    def write(self, t: np.ndarray, series: dict[str, np.ndarray],
              poses: np.ndarray | None = None, deviations: np.ndarray | None = None,
              actuator_values: np.ndarray | None = None,
              assembled: np.ndarray | None = None) -> None:
        """Append one row per ``t`` (shape (n,)), from ``series`` (each shape (n,)).

        ``poses`` shape (n, 6), ``deviations`` shape (n,) and ``actuator_values`` shape
        (n, actuators) (default NaN); ``assembled`` shape (n,) bool (default: every sample).
        """
        n = len(t)
        done = np.ones(n, bool) if assembled is None else np.asarray(assembled, bool)
        poses = np.full((n, 6), np.nan) if poses is None else poses
        deviations = np.full(n, np.nan) if deviations is None else deviations
        acts = (np.full((n, len(self.actuators)), np.nan) if actuator_values is None
                else np.asarray(actuator_values, dtype=float).reshape(n, len(self.actuators)))
        cells = [csv_cells(name, series[name]) for name in self.series]
        rows = [[repr(float(tv))] + [repr(float(x)) for x in acts[i]]
                + [repr(float(x)) for x in poses[i]] + [repr(float(deviations[i]))]
                + [c[i] for c in cells] + ["true" if done[i] else "false"]
                for i, tv in enumerate(t)]
        with self._writing():
            self.w.writerows(rows)

    def close(self, quiet: bool = False) -> None:
        """Close the file (the rows written are whole); ``quiet``: ignore a failure to."""
        if quiet:
            with contextlib.suppress(OSError, UsageError):
                self.fh.close()
            return
        with self._writing():
            self.fh.close()

    def __enter__(self) -> SeriesCsv:
        return self

    def __exit__(self, exc_type, *exc: object) -> None:
        self.close(quiet=exc_type is not None)
