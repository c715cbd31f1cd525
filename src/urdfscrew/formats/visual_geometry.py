"""The links' visual geometry, as triangle meshes in each link's frame.

What a robot looks like, for the views (:mod:`urdfscrew.figures.visual_traces`); the analysis
never reads it. Two sources:

- **URDF** ``<visual>`` elements, parsed by yourdfpy (boxes, cylinders, spheres and meshes,
  with their ``<origin>``, ``scale`` and ``<material>`` colour); mesh files are read by trimesh
  (STL, OBJ, PLY, COLLADA ``.dae``, ...). A mesh's ``package://PKG/...`` is looked up as
  :func:`package_folder` says, a relative name beside the model file.
- **MJCF** geoms of the compiled MuJoCo model (:func:`mjcf_visuals`): boxes, spheres,
  capsules, cylinders, ellipsoids and meshes, in their body's frame.

Each visual is made coarser (:func:`~urdfscrew.formats.mesh_decimation.decimate`) so that
together they hold at most ``max_faces`` triangles, shared in proportion to what each has. A
file whose meshes cannot be found or read is drawn without them, and
:attr:`VisualGeometry.warnings` says so (never silently).

Lengths are the model's (metres for URDF); rotations are proper (det = +1), the mesh vertices
already scaled.
"""

from __future__ import annotations

import importlib.metadata
import io
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ModelError
from .mesh_decimation import decimate
from .models import MAX_FILE_BYTES
from .ros_packages import PackageSearch

#: Colour of a visual that states none (RGBA, 0..1).
DEFAULT_RGBA = (0.62, 0.64, 0.70, 1.0)
#: Default triangle budget of a whole robot.
MAX_FACES = 20_000


@dataclass(frozen=True)
class LinkVisual:
    """One visual of one link.

    Attributes:
        link: the link (a URDF link name, or an MJCF body name).
        vertices: shape (n, 3), in the link's frame (model length units).
        faces: shape (m, 3), vertex indices (counter-clockwise seen from outside).
        rgba: colour, each in 0..1.
        what: what it was, for messages ("mesh base.dae", "box", ...).
    """

    link: str
    vertices: np.ndarray
    faces: np.ndarray
    rgba: tuple[float, float, float, float]
    what: str

    def to_dict(self) -> dict:
        """Link, kind, counts and colour (not the arrays)."""
        return {"link": self.link, "what": self.what, "vertices": int(len(self.vertices)),
                "faces": int(len(self.faces)), "rgba": list(self.rgba)}


@dataclass(frozen=True)
class VisualGeometry:
    """Every link's visuals, within a face budget.

    Attributes:
        visuals: one :class:`LinkVisual` per drawn visual.
        unread: the mesh files that could not be found or read, with why (one line each).
        faces_read: triangles in the file's visuals as read.
        faces_kept: triangles kept (≤ the budget asked for).
    """

    visuals: tuple[LinkVisual, ...] = ()
    unread: tuple[str, ...] = ()
    faces_read: int = 0
    faces_kept: int = 0

    @property
    def warnings(self) -> tuple[str, ...]:
        """What the user should know (one line each): meshes not drawn."""
        if not self.unread:
            return ()
        n = len(self.unread)
        return (f"{n} visual mesh file{'s' if n > 1 else ''} not drawn (first: "
                f"{self.unread[0]}); the view shows the rest of the robot and its skeleton",)

    def to_dict(self) -> dict:
        """Counts, the visuals' summaries and what was not drawn."""
        return {"faces_read": self.faces_read, "faces_kept": self.faces_kept,
                "visuals": [v.to_dict() for v in self.visuals], "unread": list(self.unread)}


def _trimesh():
    try:
        import trimesh
    except ImportError:  # a dependency of yourdfpy, so of urdfscrew
        raise ModelError("visual geometry needs trimesh (installed with yourdfpy):"
                         " pip install yourdfpy") from None
    return trimesh


def example_robot_data_share() -> Path | None:
    """The folder ``package://example-robot-data/...`` names, or None when not installed."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    share = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data")))
    return share if share.is_dir() else None


def _package_name(folder: Path) -> str | None:
    try:
        text = (folder / "package.xml").read_text(encoding="utf-8", errors="replace")[:100_000]
    except OSError:
        return None
    m = re.search(r"<name>\s*([^<\s]+)\s*</name>", text)
    return m.group(1) if m else None


def package_folder(pkg: str, model_dir: Path | None,
                   packages: Mapping[str, Path] | None = None) -> Path | None:
    """The folder of ROS package ``pkg`` for a mesh's ``package://pkg/...``, or None.

    In this order: ``packages`` (the user's mapping); example-robot-data's share folder for
    ``example-robot-data``; from the model's folder up to the file system's root, a folder
    called ``pkg`` or holding a ``package.xml`` that names ``pkg``, itself or one of its
    subfolders; then ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH`` as ``$(find pkg)`` searches
    them (:mod:`urdfscrew.formats.ros_packages`).
    """
    if packages and pkg in packages:
        return Path(packages[pkg])
    if pkg == "example-robot-data":
        return example_robot_data_share()
    for folder in () if model_dir is None else (model_dir, *model_dir.parents):
        candidates = [folder]
        try:
            candidates += sorted(p for p in folder.iterdir() if p.is_dir())
        except OSError:
            pass
        for c in candidates:
            if c.name == pkg or _package_name(c) == pkg:
                return c
    return PackageSearch.from_environment().find_in_environment(pkg)


def mesh_path(uri: str, model_dir: Path | None,
              packages: Mapping[str, Path] | None = None) -> tuple[Path | None, str]:
    """The file a URDF mesh ``filename`` names, or None with why.

    ``package://PKG/rest`` (see :func:`package_folder`), ``file://`` and absolute paths, and
    paths relative to the model's folder.
    """
    if uri.startswith("package://"):
        pkg, _, rest = uri[len("package://"):].partition("/")
        root = package_folder(pkg, model_dir, packages)
        if root is None:
            return None, f"{uri}: package '{pkg}' not found"
        path = root / rest
    elif uri.startswith("file://"):
        path = Path(uri[len("file://"):])
    else:
        path = Path(uri)
        if not path.is_absolute():
            if model_dir is None:
                return None, f"{uri}: a relative path, and the model has no folder"
            path = model_dir / path
    if not path.is_file():
        return None, f"{uri}: no such file"
    if path.stat().st_size > MAX_FILE_BYTES:
        return None, f"{uri}: larger than {MAX_FILE_BYTES / 1e6:.0f} MB"
    return path, ""


def _mesh_colour(mesh) -> tuple[float, float, float, float] | None:
    visual = getattr(mesh, "visual", None)
    try:
        if visual is not None and getattr(visual, "kind", None) == "texture":
            visual = visual.to_color()
        c = np.asarray(visual.main_color, dtype=float) / 255.0 if visual is not None else None
    except Exception:  # noqa: BLE001 - a colour is a nicety; trimesh's visuals vary
        return None
    if c is None or c.shape != (4,) or not np.all(np.isfinite(c)):
        return None
    return tuple(float(x) for x in c)


def _placed(vertices: np.ndarray, origin: np.ndarray | None) -> np.ndarray:
    if origin is None:
        return vertices
    o = np.asarray(origin, dtype=float)
    return vertices @ o[:3, :3].T + o[:3, 3]


def within_budget(visuals: list[LinkVisual], max_faces: int) -> VisualGeometry:
    """``visuals`` made coarser to ``max_faces`` triangles together, shared in proportion."""
    read = sum(len(v.faces) for v in visuals)
    out = []
    for v in visuals:
        share = len(v.faces) if read <= max_faces else max(
            12, int(max_faces * len(v.faces) / read))
        verts, faces = decimate(v.vertices, v.faces, share)
        if len(faces):
            out.append(LinkVisual(v.link, verts, faces, v.rgba, v.what))
    return VisualGeometry(tuple(out), (), read, sum(len(v.faces) for v in out))


def urdf_visuals(urdf: str, model_dir: Path | None = None,
                 packages: Mapping[str, Path] | None = None,
                 max_faces: int = MAX_FACES) -> VisualGeometry:
    """The ``<visual>`` geometry of a URDF text (module docstring).

    Args:
        urdf: the URDF text (xacro rendered; extension elements are ignored).
        model_dir: the model file's folder (relative mesh names, package search).
        packages: ROS package name -> folder, for ``package://`` (see :func:`package_folder`).
        max_faces: the triangle budget of the whole robot.

    Raises:
        ModelError: the text cannot be parsed as URDF.
    """
    trimesh = _trimesh()
    import yourdfpy

    try:
        robot = yourdfpy.URDF.load(io.BytesIO(urdf.encode("utf-8")), build_scene_graph=False,
                                   load_meshes=False).robot
    except Exception as exc:  # noqa: BLE001 - yourdfpy raises many kinds on bad XML
        raise ModelError(f"cannot read the URDF's visual elements ({type(exc).__name__})"
                         ) from None
    # a material is named at the top level or in any visual, and used by its name anywhere
    named = {m.name: m for m in robot.materials if m.name and m.color is not None}
    for link in robot.links:
        for vis in link.visuals:
            mat = vis.material
            if mat is not None and mat.name and mat.color is not None:
                named.setdefault(mat.name, mat)
    visuals: list[LinkVisual] = []
    unread: list[str] = []
    cache: dict[Path, object] = {}
    for link in robot.links:
        for vis in link.visuals:
            g = vis.geometry
            if g is None:
                continue
            rgba = None
            mat = vis.material
            if mat is not None and mat.color is None and mat.name in named:
                mat = named[mat.name]
            if mat is not None and mat.color is not None:
                rgba = tuple(float(x) for x in mat.color.rgba)
            if g.box is not None:
                mesh, what = trimesh.creation.box(extents=np.asarray(g.box.size, float)), "box"
            elif g.cylinder is not None:
                mesh = trimesh.creation.cylinder(radius=float(g.cylinder.radius),
                                                 height=float(g.cylinder.length), sections=24)
                what = "cylinder"
            elif g.sphere is not None:
                mesh = trimesh.creation.icosphere(subdivisions=2, radius=float(g.sphere.radius))
                what = "sphere"
            elif g.mesh is not None:
                path, why = mesh_path(str(g.mesh.filename), model_dir, packages)
                if path is None:
                    unread.append(why)
                    continue
                if path not in cache:
                    try:
                        cache[path] = trimesh.load(str(path), force="mesh", process=False)
                    except Exception as exc:  # noqa: BLE001 - mesh readers raise anything
                        cache[path] = f"{g.mesh.filename}: unreadable ({type(exc).__name__})"
                mesh = cache[path]
                if isinstance(mesh, str) or not len(getattr(mesh, "faces", ())):
                    unread.append(mesh if isinstance(mesh, str)
                                  else f"{g.mesh.filename}: no triangles")
                    continue
                what = f"mesh {path.name}"
                if rgba is None:
                    rgba = _mesh_colour(mesh)
                scale = g.mesh.scale
                verts = np.asarray(mesh.vertices, float) * (
                    1.0 if scale is None else np.asarray(scale, float))
                visuals.append(LinkVisual(link.name, _placed(verts, vis.origin),
                                          np.asarray(mesh.faces, np.int64),
                                          rgba or DEFAULT_RGBA, what))
                continue
            else:
                continue
            visuals.append(LinkVisual(link.name, _placed(np.asarray(mesh.vertices, float),
                                                         vis.origin),
                                      np.asarray(mesh.faces, np.int64), rgba or DEFAULT_RGBA,
                                      what))
    out = within_budget(visuals, max_faces)
    return VisualGeometry(out.visuals, tuple(unread), out.faces_read, out.faces_kept)
