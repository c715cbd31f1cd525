"""Storing workspace maps: ``.npz`` (numpy) and ``.zarr`` stores, and resuming interrupted maps.

Both hold the same keys (documented in docs/analysis.md): the arrays of
:class:`~urdfscrew.maps.map_result.MapResult` shaped like the grid (``q`` with one more axis of
``nq``), the axes (``axis_names``, ``axis_lo``, ``axis_hi``, ``axis_n``), the boundary points
(``boundary_kind``, ``boundary_axis``, ``boundary_coordinates`` (M, n_axes), ``boundary_cell``,
``boundary_index``, ``boundary_reachable_edge``, ``boundary_q``, and ``boundaries_json``: each
point's full JSON), and ``meta_json`` (the map's definition and notes).

While a map runs, every finished chunk is kept: in ``MAP.npz.partial/`` (one file per chunk,
written atomically) or, for Zarr, in the store itself (each chunk of every array is one Zarr
chunk, written by the worker that computed it, then marked in ``chunk_done``). Each chunk is kept
with the SHA-256 of its arrays (:func:`chunk_digest`). Re-running the same map with the same
output resumes: finished chunks are read back, not recomputed; a chunk whose arrays are not all
there, or not what was written (a file deleted, truncated or changed), is computed again.
A complete ``.npz`` map re-run is read back whole, its cells and its boundary points
(:meth:`NpzStore.read_boundaries`): nothing is computed and the file is not rewritten (unless
it was written without boundaries and the re-run asks for them).

A store remembers the map's *definition* (a JSON object: what its numbers depend on, built by
:func:`urdfscrew.maps.workspace.workspace_map`) and refuses to resume another map: one line
saying what differs (:func:`differences`), e.g. the model, when the map was started with other
xacro arguments or from an edited file.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import zipfile
import zlib
from collections.abc import Mapping

import numpy as np

from ..errors import MissingDependency, UsageError
from ..formats.output_files import atomic_write, missing_folder
from .grids import Grid
from .map_result import ARRAYS, MapResult


def open_store(path: str, definition: dict):
    """The store for ``path`` (``.npz`` or ``.zarr``), created or opened to resume.

    Raises:
        UsageError: another extension, a store holding a different map, or an unwritable path.
    """
    low = path.lower().rstrip("/")
    if low.endswith(".npz"):
        return NpzStore(path, definition)
    if low.endswith(".zarr"):
        return ZarrStore(path, definition)
    raise UsageError(f"--out {path}: the output must end in .npz or .zarr")


#: Keys of a definition that explain a difference but are not compared: the model's name (the
#: same file reached by another path is the same map) and its xacro arguments (two sets
#: rendering the same mechanism give the same map). The mechanism itself is compared.
HINT_KEYS = ("model", "xacro_args")
#: Keys that follow from the mechanism: when it differs, they are not listed again.
_DERIVED = ("nq", "drawn_q", "generic_constraint_order")
_MISSING = object()


def _axes_text(axes) -> str:
    try:
        return ", ".join(f"{a['name']}={a['lo']:.10g}:{a['hi']:.10g}:{a['n']}" for a in axes)
    except (TypeError, KeyError, ValueError):
        return "other axes"


def _mechanism_phrase(old: Mapping, new: Mapping) -> str:
    text = "the model differs from the one the map was started with"
    if old.get("model") is not None and old.get("model") != new.get("model"):
        return f"the model differs: the map was started with {old['model']}"
    a, b = old.get("xacro_args"), new.get("xacro_args")
    if isinstance(a, dict) and isinstance(b, dict):
        names = sorted(k for k in {*a, *b} if a.get(k) != b.get(k))
        if names:
            return f"{text} (its xacro arguments {', '.join(names)} differ)"
    return f"{text} (its file or the reader options changed)"


#: The words for a differing key; ``{}`` is the store's value.
_WORDS = {"over": "the kind of map (over) differs: it was started over {}",
          "fixed": "the held values (fixed) differ from the ones the map was started with",
          "actuators": "the actuators differ (the map was started with {})",
          "held": "the joints held differ (the map was started holding {})",
          "tol": "the rank tolerance differs (the map was started with {})",
          "chunk_cells": "the chunk size differs (the map was started with {} cells per chunk)",
          "generic_constraint_order": "the generic platform constraint order differs (the map"
                                      " was started with {})",
          "nq": "the drawn configuration differs from the one the map was started with",
          "drawn_q": "the drawn configuration differs from the one the map was started with"}


def _phrase(key: str, old: Mapping, new: Mapping) -> str:
    """The words for one differing key (``old``: the store's definition)."""
    if key == "mechanism":
        return _mechanism_phrase(old, new)
    was = old.get(key)
    if key == "axes":
        return f"the axes differ (the map was started with {_axes_text(was)})"
    if key == "software":
        versions = ", ".join(f"{k} {v}" for k, v in was.items()) if isinstance(was, dict) else ""
        return f"the map was started by another version ({versions or 'unknown'})"
    if key in _WORDS:
        shown = ", ".join(map(str, was)) if isinstance(was, list) else was
        return _WORDS[key].format("none" if shown in ("", None) else shown)
    return f"its {key} differs"


def differences(old: Mapping, new: Mapping) -> list[str]:
    """What differs between the definition a store holds (``old``) and a new one, in words.

    Keys in :data:`HINT_KEYS` are not compared; when the mechanism differs, the keys that
    follow from it are not listed again. Empty when the two define the same map.
    """
    keys = [k for k in dict.fromkeys([*old, *new])
            if k not in HINT_KEYS and old.get(k, _MISSING) != new.get(k, _MISSING)]
    if "software" in keys and "software" not in old:  # a store of an earlier urdfscrew
        return ["the map was started by an earlier urdfscrew, which did not record what its"
                " numbers depend on"]
    if "mechanism" in keys:
        keys = [k for k in keys if k not in _DERIVED]
    return list(dict.fromkeys(_phrase(k, old, new) for k in keys))


def _refuse(path: str, old: Mapping, new: Mapping) -> None:
    """Raise the one-line refusal of a store holding another map, if it does."""
    why = differences(old, new)
    if why:
        raise UsageError(f"{path} holds another map: {'; '.join(why)}; remove it or choose"
                         " another output to start a new map")


def chunk_digest(arrays: Mapping[str, np.ndarray]) -> str:
    """The SHA-256 (hex) of a chunk's arrays: names, dtypes, shapes and bytes, by name."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape};".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _block(grid: Grid, chunk_cells: int, k: int) -> tuple[slice, ...]:
    return grid.chunks(chunk_cells)[k]


class NpzStore:
    """A map kept as ``.npz``, with its finished chunks in ``PATH.partial/`` until complete."""

    #: The chunk arrays also go back to the caller, which writes the whole map at the end.
    streams = False

    def __init__(self, path: str, definition: dict) -> None:
        self.path, self.definition = path, definition
        self.partial = path + ".partial"
        spec = os.path.join(self.partial, "definition.json")
        self.complete, self.meta = False, {}
        if os.path.isdir(path):
            raise UsageError(f"--out {path}: cannot write the map: it is a folder; give a file"
                             " name ending in .npz")
        if os.path.isfile(path) and not os.path.isdir(self.partial):
            try:
                with np.load(path) as data:
                    meta = json.loads(str(data["meta_json"]))
                old = meta["definition"]
            except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile, TypeError):
                raise UsageError(f"{path} exists and is not a map; remove it or choose another"
                                 " output") from None
            _refuse(path, old, definition)
            self.complete, self.meta = True, meta
            return
        _refuse_missing_folder(path)
        try:
            os.makedirs(self.partial, exist_ok=True)  # its folder exists: one level
            if os.path.isfile(spec):
                with open(spec, encoding="utf-8") as fh:
                    old = json.load(fh)
                _refuse(self.partial, old, definition)
            else:
                _atomic_text(spec, json.dumps(definition))
        except OSError as exc:
            raise UsageError(f"--out {path}: cannot write there: {exc.strerror}") from None

    def done_chunks(self, n_chunks: int) -> set[int]:
        """The chunks kept as finished (:meth:`read_chunk` checks that each is whole)."""
        if self.complete:
            return set(range(n_chunks))
        return {k for k in range(n_chunks)
                if os.path.isfile(os.path.join(self.partial, f"chunk_{k}.npz"))}

    def write_chunk(self, grid: Grid, chunk_cells: int, res) -> None:
        """Keep chunk ``res.k`` (a :class:`~urdfscrew.maps.cells.ChunkResult`) with its digest."""
        target = os.path.join(self.partial, f"chunk_{res.k}.npz")
        _atomic_npz(target, np.savez, messages_json=json.dumps(res.messages),
                    digest=chunk_digest(res.arrays), **res.arrays)

    def read_chunk(self, k: int) -> tuple[dict[str, np.ndarray], dict[int, str]] | None:
        """A finished chunk's arrays and messages; None when the chunk is not whole.

        Not whole: its file cannot be read (truncated, not a zip), an array or the messages
        are missing, or the arrays are not the ones written (their digest differs).
        """
        try:
            with np.load(os.path.join(self.partial, f"chunk_{k}.npz")) as data:
                arrays = {key: data[key] for key in (*ARRAYS, "q")}
                msgs = {int(r): m for r, m in json.loads(str(data["messages_json"])).items()}
                digest = str(data["digest"])
        except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
            return None
        return (arrays, msgs) if chunk_digest(arrays) == digest else None

    def write_lines(self, i: int, digest: str, found: dict) -> None:
        """Keep boundary task ``i`` (its points and notes, as JSON).

        Not kept for a complete map (its ``.partial`` folder is gone): :meth:`finish` writes
        the points found into the map file.
        """
        if self.complete:
            return
        _atomic_text(os.path.join(self.partial, f"lines_{i}.json"),
                     json.dumps({"digest": digest, **found}))

    def read_lines(self, i: int, digest: str) -> dict | None:
        """Boundary task ``i`` as kept, or None (not kept, damaged, or of other lines)."""
        if self.complete:
            return None
        try:
            with open(os.path.join(self.partial, f"lines_{i}.json"), encoding="utf-8") as fh:
                got = json.load(fh)
        except (OSError, ValueError):
            return None
        return got if isinstance(got, dict) and got.get("digest") == digest else None

    def read_complete(self) -> dict[str, np.ndarray]:
        """The arrays of a complete map file.

        Raises:
            UsageError: an array is missing or damaged.
        """
        try:
            with np.load(self.path) as data:
                return {key: data[key] for key in (*ARRAYS, "q")}
        except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile, zlib.error):
            raise UsageError(f"{self.path} is not a whole map (an array is missing or damaged);"
                             " remove it or choose another output") from None

    def read_boundaries(self) -> tuple[list[dict], dict] | None:
        """A complete map's boundary points (each as ``BoundaryPoint.to_dict``) and its meta.

        None when the map was written without searching its boundaries (``boundaries_searched``
        false) or is not complete (its points are in its boundary tasks, :meth:`read_lines`).

        Raises:
            UsageError: the points are missing or damaged.
        """
        if not self.complete or not self.meta.get("boundaries_searched", True):
            return None
        try:
            with np.load(self.path) as data:
                points = json.loads(str(data["boundaries_json"]))
        except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile, zlib.error):
            points = None
        if not isinstance(points, list) or not all(isinstance(p, dict) for p in points):
            raise UsageError(f"{self.path} is not a whole map (its boundary points are missing"
                             " or damaged); remove it or choose another output")
        return points, self.meta

    def finish(self, keys: dict[str, np.ndarray]) -> None:
        """Write the complete map (atomically) and drop the partial chunks."""
        _atomic_npz(self.path, np.savez_compressed, **keys)
        shutil.rmtree(self.partial, ignore_errors=True)


class ZarrStore:
    """A map kept as a Zarr store: arrays chunked like the map's chunks (module docstring)."""

    #: Workers write the chunk arrays here; they are read back from the store, lazily.
    streams = True

    def __init__(self, path: str, definition: dict) -> None:
        try:
            import zarr
        except ImportError:
            raise MissingDependency("zarr", "a .zarr output") from None
        self.path, self.definition = path, definition
        self.complete = False
        _refuse_missing_folder(path)
        try:
            root = zarr.open_group(path, mode="a")
        except Exception as exc:  # zarr raises several kinds for a path that is not a store
            raise UsageError(f"--out {path}: cannot open or create a Zarr store there:"
                             f" {exc}") from None
        old = root.attrs.get("definition")
        if old is None:
            self._create(root, definition)
        else:
            _refuse(path, old, definition)

    def _create(self, root, definition: dict) -> None:
        grid = Grid(tuple(_axes(definition)))
        chunk_cells = int(definition["chunk_cells"])
        cs = grid.chunk_shape(chunk_cells)
        nq = int(definition["nq"])
        from .cells import empty_arrays

        proto = empty_arrays((1,), nq)
        for name in ARRAYS:
            a = proto[name]
            root.create_array(name, shape=grid.shape, chunks=cs, dtype=a.dtype,
                              fill_value=a.flat[0], overwrite=True)
        root.create_array("q", shape=(*grid.shape, nq), chunks=(*cs, nq), dtype="f8",
                          fill_value=np.nan, overwrite=True)
        n_chunks = len(grid.chunks(chunk_cells))
        root.create_array("chunk_done", shape=(n_chunks,), chunks=(1,), dtype="i1",
                          fill_value=0, overwrite=True)
        root.create_group("messages", overwrite=True)
        root.attrs["definition"] = definition

    def _root(self, mode: str = "a"):
        import zarr

        return zarr.open_group(self.path, mode=mode)

    def done_chunks(self, n_chunks: int) -> set[int]:
        """The chunks marked finished (:meth:`read_chunk` checks that each is whole)."""
        done = self._root()["chunk_done"]
        try:
            flags = np.asarray(done[:])
        except Exception:  # a damaged flag chunk (the codec's error): read them one by one
            flags = np.zeros(n_chunks, np.int8)
            for k in range(n_chunks):
                try:
                    flags[k] = done[k]
                except Exception:
                    continue
        return {int(k) for k in np.nonzero(flags)[0]}

    def write_chunk(self, grid: Grid, chunk_cells: int, res) -> None:
        """Write chunk ``res.k`` into its own Zarr chunks and its digest, then mark it done.

        Its messages and digest go to its own group (``messages/chunk_<k>``): no file is shared
        with another chunk, so workers never race.
        """
        root = self._root()
        block = _block(grid, chunk_cells, res.k)
        stored = {}
        for name in (*ARRAYS, "q"):
            stored[name] = np.asarray(res.arrays[name], dtype=root[name].dtype)
            root[name][block] = stored[name]
        grp = root.create_group(f"messages/chunk_{res.k}", overwrite=True)
        grp.attrs.update({"messages": {str(r): m for r, m in res.messages.items()},
                          "digest": chunk_digest(stored)})
        root["chunk_done"][res.k] = 1

    def read_chunk(self, k: int) -> tuple[dict[str, np.ndarray], dict[int, str]] | None:
        """A finished chunk's arrays and messages; None when the chunk is not whole.

        Not whole: a Zarr chunk of one of its arrays is missing (it would read as the fill
        value: unreachable cells) or cannot be decoded (truncated), its messages are missing,
        or the arrays are not the ones written (their digest differs).
        """
        d = self.definition
        block = _block(Grid(tuple(_axes(d))), int(d["chunk_cells"]), k)
        try:
            root = self._root()
            arrays = {name: np.asarray(root[name][block]) for name in (*ARRAYS, "q")}
            attrs = root[f"messages/chunk_{k}"].attrs
            msgs, digest = attrs["messages"], attrs["digest"]
            msgs = {int(r): m for r, m in msgs.items()}
        except Exception:  # zarr and its codecs raise many kinds for a damaged chunk
            return None
        return (arrays, msgs) if chunk_digest(arrays) == digest else None

    def write_lines(self, i: int, digest: str, found: dict) -> None:
        """Keep boundary task ``i`` (its points and notes as JSON) in ``boundary_tasks/``."""
        grp = self._root().require_group("boundary_tasks")
        grp.attrs[f"task_{i}"] = json.dumps({"digest": digest, **found})

    def read_lines(self, i: int, digest: str) -> dict | None:
        """Boundary task ``i`` as kept, or None (not kept, damaged, or of other lines)."""
        try:
            got = json.loads(self._root()["boundary_tasks"].attrs[f"task_{i}"])
        except Exception:  # not there (zarr's KeyError), or damaged
            return None
        return got if isinstance(got, dict) and got.get("digest") == digest else None

    def arrays(self) -> dict:
        """The map's arrays as Zarr arrays (read lazily)."""
        root = self._root()
        return {name: root[name] for name in (*ARRAYS, "q")}

    def finish(self, keys: dict[str, np.ndarray]) -> None:
        """Write the boundary points and the metadata (the grid arrays are already there)."""
        root = self._root()
        for name, val in keys.items():
            if name in ARRAYS or name == "q":
                continue
            arr = np.asarray(val)
            if arr.dtype.kind == "U":
                root.attrs[name] = arr.tolist()
                continue
            root.create_array(name, shape=arr.shape, dtype=arr.dtype, overwrite=True,
                              chunks=tuple(max(1, d) for d in arr.shape))
            if arr.size:
                root[name][...] = arr
        root.attrs["complete"] = True


def _refuse_missing_folder(path: str) -> None:
    """No map creates a folder: the output's folder must exist (as for every output)."""
    folder = missing_folder(path)
    if folder is not None:
        raise UsageError(f"--out {path}: cannot write the map: the folder '{folder}' does not"
                         " exist")


def _axes(definition: dict):
    from .grids import Axis

    return [Axis(a["name"], a["lo"], a["hi"], a["n"]) for a in definition["axes"]]


def _atomic_npz(path: str, save, **arrays) -> None:
    """``save(tmp, **arrays)`` into a temporary file beside ``path``, then renamed onto it.

    The file gets the umask's mode, as every output (:mod:`urdfscrew.formats.output_files`).

    Raises:
        UsageError: it cannot be written (the temporary file is removed).
    """
    try:
        atomic_write(path, lambda tmp: save(tmp, **arrays), suffix=".tmp.npz")
    except OSError as exc:
        raise UsageError(f"--out {path}: cannot write the map: {exc.strerror or exc}") from None


def _atomic_text(path: str, text: str) -> None:
    def write(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)

    atomic_write(path, write)


def lines_digest(task: tuple) -> str:
    """The SHA-256 (hex) of a boundary task ``("lines", groups)``: what it searches."""
    h = hashlib.sha256(f"{len(task[1])};".encode())
    for axis, items in task[1]:
        h.update(f"{axis}:{len(items)};".encode())
        for outer, qs, series in items:
            h.update(repr(tuple(outer)).encode())
            h.update(chunk_digest({"q": qs, **series}).encode())
    return h.hexdigest()


def load_map(path: str):
    """A stored map (``.npz`` or ``.zarr``) as a :class:`~urdfscrew.maps.map_result.MapResult`.

    Arrays of a Zarr store stay Zarr arrays (read lazily).

    Raises:
        UsageError: the file is not a complete map written by urdfscrew.
    """
    from .boundaries import BoundaryPoint
    from .grids import Axis

    low = path.lower().rstrip("/")
    try:
        if low.endswith(".zarr"):
            import zarr

            root = zarr.open_group(path, mode="r")
            if not root.attrs.get("complete"):
                raise KeyError("complete")
            arrays = {name: root[name] for name in (*ARRAYS, "q")}
            poses = {}
            meta = json.loads(root.attrs["meta_json"][0] if isinstance(
                root.attrs["meta_json"], list) else root.attrs["meta_json"])
            points = json.loads(root.attrs["boundaries_json"][0] if isinstance(
                root.attrs["boundaries_json"], list) else root.attrs["boundaries_json"])
        else:
            with np.load(path) as data:
                arrays = {name: data[name] for name in (*ARRAYS, "q")}
                poses = {name: data[name] for name in ("platform_pose", "pose_deviation")
                         if name in data.files}  # derived from q, kept when known
                meta = json.loads(str(data["meta_json"]))
                points = json.loads(str(data["boundaries_json"]))
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise UsageError(f"{path}: not a complete urdfscrew map ({exc})") from None
    axes = tuple(Axis(a["name"], a["lo"], a["hi"], a["n"]) for a in meta["axes"])
    length = float(meta["length"])
    bps = tuple(BoundaryPoint.from_dict(p, length) for p in points)
    unreachable = {int(k): (v["cells"], v["first_error"]) for k, v in meta["unreachable"].items()}
    return MapResult(meta["model"], meta["over"], axes, dict(meta["fixed"]),
                     tuple(meta["actuators"]), *(arrays[name] for name in ARRAYS), arrays["q"],
                     bps, meta["generic_constraint_order"], meta["tolerance"]["rank"], length,
                     unreachable, tuple(meta["notes"]), meta["chunk_cells"],
                     meta["resumed_chunks"], tuple(meta.get("followed", ())),
                     poses.get("platform_pose"), poses.get("pose_deviation"),
                     bool(meta.get("boundaries_searched", True)))
