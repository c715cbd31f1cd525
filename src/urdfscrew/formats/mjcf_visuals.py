"""The visual geometry of an MJCF file: its geoms, from the compiled MuJoCo model.

Geoms of groups 0-2 (what MuJoCo's viewer shows by default; Menagerie puts collision geoms in
group 3) that are not fully transparent: spheres, capsules, ellipsoids, cylinders, boxes and
meshes (as MuJoCo compiled them), each in its body's frame (the link the MJCF reader names
after the body: its name, else ``body<i>``). Planes and height fields are not drawn. A file
whose mesh files are missing is compiled without them
(:mod:`urdfscrew.formats.mjcf_assets`), and those meshes are reported as not drawn.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ModelError
from .visual_geometry import MAX_FACES, LinkVisual, VisualGeometry, within_budget

#: The geom groups drawn (MuJoCo's viewer default).
VISIBLE_GROUPS = (0, 1, 2)


def _compiled(path: Path):
    try:
        import mujoco as mj
    except ImportError:
        raise ModelError("drawing an MJCF file's geoms needs MuJoCo:"
                         " pip install 'urdfscrew[mjcf]'") from None
    from .mjcf_assets import compile_without_missing_assets

    try:
        return mj, mj.MjModel.from_xml_path(str(path)), ()
    except Exception:  # noqa: BLE001 - MuJoCo raises ValueError with a long message
        pass
    try:
        without = compile_without_missing_assets(mj, mj.MjSpec.from_file(str(path)))
    except Exception:  # noqa: BLE001
        without = None
    if without is None:
        raise ModelError("MuJoCo cannot compile the MJCF for its geoms", str(path)) from None
    return mj, without.model, tuple(f"{f}: no such file" for f in without.missing)


def _quat_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = (float(v) for v in q / np.linalg.norm(q))
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _shape(mj, m, g: int, trimesh):
    """(vertices, faces, what) of geom ``g`` in its own frame, or None (not drawn)."""
    t = int(m.geom_type[g])
    size = np.asarray(m.geom_size[g], dtype=float)
    G = mj.mjtGeom
    if t == G.mjGEOM_SPHERE:
        mesh, what = trimesh.creation.icosphere(subdivisions=2, radius=size[0]), "sphere"
    elif t == G.mjGEOM_CAPSULE:
        mesh, what = trimesh.creation.capsule(height=2 * size[1], radius=size[0],
                                                   count=(16, 16)), "capsule"
    elif t == G.mjGEOM_ELLIPSOID:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        return np.asarray(mesh.vertices) * size, np.asarray(mesh.faces), "ellipsoid"
    elif t == G.mjGEOM_CYLINDER:
        mesh = trimesh.creation.cylinder(radius=size[0], height=2 * size[1], sections=24)
        what = "cylinder"
    elif t == G.mjGEOM_BOX:
        mesh, what = trimesh.creation.box(extents=2 * size), "box"
    elif t == G.mjGEOM_MESH:
        k = int(m.geom_dataid[g])
        if k < 0:
            return None
        va, vn = int(m.mesh_vertadr[k]), int(m.mesh_vertnum[k])
        fa, fn = int(m.mesh_faceadr[k]), int(m.mesh_facenum[k])
        name = mj.mj_id2name(m, mj.mjtObj.mjOBJ_MESH, k) or f"mesh{k}"
        return (np.asarray(m.mesh_vert[va:va + vn], dtype=float),
                np.asarray(m.mesh_face[fa:fa + fn], dtype=np.int64), f"mesh {name}")
    else:
        return None
    return np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int64), what


def mjcf_visuals(path: Path, max_faces: int = MAX_FACES) -> VisualGeometry:
    """The drawn geoms of the MJCF file at ``path`` (module docstring), in body frames.

    Raises:
        ModelError: MuJoCo is missing or cannot compile the file.
    """
    import trimesh

    mj, m, unread = _compiled(Path(path))
    visuals = []
    for g in range(m.ngeom):
        rgba = np.asarray(m.geom_rgba[g], dtype=float)
        mat = int(m.geom_matid[g])
        if mat >= 0:
            rgba = np.asarray(m.mat_rgba[mat], dtype=float)
        if int(m.geom_group[g]) not in VISIBLE_GROUPS or rgba[3] <= 0.0:
            continue
        shape = _shape(mj, m, g, trimesh)
        if shape is None:
            continue
        verts, faces, what = shape
        R = _quat_matrix(np.asarray(m.geom_quat[g], dtype=float))
        b = int(m.geom_bodyid[g])
        link = "world" if b == 0 else (mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, b) or f"body{b}")
        visuals.append(LinkVisual(link, verts @ R.T + np.asarray(m.geom_pos[g], float), faces,
                                  tuple(float(x) for x in rgba), what))
    out = within_budget(visuals, max_faces)
    return VisualGeometry(out.visuals, unread, out.faces_read, out.faces_kept)
