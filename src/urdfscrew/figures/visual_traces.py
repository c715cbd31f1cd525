"""The robot's own look in the interactive view: its links' visual geometry as one mesh.

:func:`mechanism_visuals` reads the visuals of the file a mechanism was loaded from
(:mod:`urdfscrew.formats.visual_geometry`: URDF ``<visual>`` elements through yourdfpy and
trimesh, MJCF geoms through MuJoCo). :func:`visual_trace` places them at one configuration as
one translucent plotly ``mesh3d`` trace (one legend entry, "visual geometry", that shows or
hides them); :func:`visual_frame` gives the vertex coordinates of another configuration, for a
sweep's animation frames (the triangles and colours are sent once).

Size: each frame repeats every vertex, so the triangle budget shrinks with the number of
frames (:func:`face_budget`): about 20 000 triangles for one configuration, about 3 500 for a
200-sample sweep, whose HTML then holds about 7 MB of vertex data. Coordinates are rounded to
10⁻³ of the mechanism's characteristic length.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..formats.visual_geometry import MAX_FACES, VisualGeometry, urdf_visuals
from ..mechanism.link_placements import link_placements

#: Triangles of all frames together (the budget of :func:`face_budget`).
FRAME_FACES = 700_000
#: Opacity of the visual geometry (the screws stay visible through it).
OPACITY = 0.35
NAME = "visual geometry"


def face_budget(n_frames: int) -> int:
    """Triangles per frame for a view of ``n_frames`` frames (module docstring)."""
    return int(min(MAX_FACES, max(800, FRAME_FACES // max(int(n_frames), 1))))


def mechanism_visuals(mech, max_faces: int = MAX_FACES) -> VisualGeometry:
    """The visual geometry of the file ``mech`` was loaded from (empty when there is none).

    Raises:
        ModelError: the file's visual elements cannot be read.
    """
    d = getattr(mech, "description", None)
    if d is None:
        return VisualGeometry()
    model_dir = Path(d.path).parent if d.path else None
    if d.reader == "mjcf" and d.path:
        from ..formats.mjcf_visuals import mjcf_visuals

        return mjcf_visuals(Path(d.path), max_faces)
    if "<visual" not in d.urdf:
        return VisualGeometry()
    packages = {k: Path(v) for k, v in getattr(d, "packages", ())}
    return urdf_visuals(d.urdf, model_dir, packages, max_faces=max_faces)


def _decimals(length: float) -> int:
    return max(0, math.ceil(-math.log10(1e-3 * length))) if length > 0 else 4


def _placed_vertices(geom: VisualGeometry, placements: np.ndarray) -> np.ndarray:
    """Shape (n, 3): every visual's vertices in the world (placements (n_visuals, 4, 4)).

    A configuration not assembled (every placement NaN) puts every vertex at the origin: the
    mesh is then drawn as nothing.
    """
    if not np.all(np.isfinite(placements)):
        return np.zeros((sum(len(v.vertices) for v in geom.visuals), 3))
    parts = [v.vertices @ T[:3, :3].T + T[:3, 3]
             for v, T in zip(geom.visuals, placements, strict=True)]
    return np.concatenate(parts) if parts else np.zeros((0, 3))


def placed_geometry(mech, geom: VisualGeometry, qs: np.ndarray
                    ) -> tuple[VisualGeometry, np.ndarray]:
    """The visuals whose links ``mech`` has, and where they are at each configuration.

    Args:
        mech: the mechanism.
        geom: its visuals.
        qs: shape (k, nq); rows of NaN for configurations not assembled.

    Returns:
        (the visuals kept, shape (k, n_kept, 4, 4) world <- link). A visual of a link the
        model does not have as a frame is dropped (its name added to ``unread``), except the
        MJCF world body's, which is the world frame.
    """
    links = [v.link for v in geom.visuals]
    T, missing = link_placements(mech.model, qs, links)
    keep = [i for i, v in enumerate(geom.visuals) if v.link not in missing or v.link == "world"]
    T = T[:, keep]
    for j, i in enumerate(keep):
        if geom.visuals[i].link in missing:  # the world body: identity where assembled
            ok = np.all(np.isfinite(qs), axis=1)
            T[ok, j] = np.eye(4)
    dropped = sorted({v.link for v in geom.visuals if v.link in missing and v.link != "world"})
    kept = VisualGeometry(tuple(geom.visuals[i] for i in keep),
                          geom.unread + tuple(f"link '{n}': not a link of the model"
                                              for n in dropped),
                          geom.faces_read, sum(len(geom.visuals[i].faces) for i in keep))
    return kept, T


def _xyz(vertices: np.ndarray, decimals: int) -> dict:
    r = np.round(vertices, decimals)
    return {"x": r[:, 0].tolist(), "y": r[:, 1].tolist(), "z": r[:, 2].tolist()}


def visual_trace(geom: VisualGeometry, placements: np.ndarray, length: float) -> dict:
    """The ``mesh3d`` trace (a dict) of ``geom`` at one configuration's ``placements``."""
    offsets = np.cumsum([0] + [len(v.vertices) for v in geom.visuals])
    faces = np.concatenate([v.faces + o for v, o in zip(geom.visuals, offsets, strict=False)])
    colours = [f"rgb({int(255 * v.rgba[0])},{int(255 * v.rgba[1])},{int(255 * v.rgba[2])})"
               for v in geom.visuals for _ in range(len(v.faces))]
    return {"type": "mesh3d", **_xyz(_placed_vertices(geom, placements), _decimals(length)),
            "i": faces[:, 0].tolist(), "j": faces[:, 1].tolist(), "k": faces[:, 2].tolist(),
            "facecolor": colours, "opacity": OPACITY, "flatshading": True,
            "lighting": {"ambient": 0.6, "diffuse": 0.6, "specular": 0.1},
            "name": NAME, "showlegend": True, "legendgroup": "visuals", "hoverinfo": "skip",
            "meta": {"system": NAME, "part": "visuals"}}


def visual_frame(geom: VisualGeometry, placements: np.ndarray, length: float) -> dict:
    """The frame data of ``geom`` at another configuration: the vertices only."""
    return {"type": "mesh3d",
            **_xyz(_placed_vertices(geom, placements), _decimals(length))}


def visual_traces(mech, qs: Sequence[np.ndarray | None], geom: VisualGeometry
                  ) -> tuple[VisualGeometry, dict, list[dict]]:
    """The visuals drawn, the first configuration's trace and every configuration's frame data.

    Args:
        mech: the mechanism.
        qs: per frame, its q (shape (nq,)) or None where not assembled.
        geom: the visuals (:func:`mechanism_visuals`).
    """
    rows = np.array([np.full(mech.model.nq, np.nan) if q is None else np.asarray(q, float)
                     for q in qs]).reshape(len(qs), mech.model.nq)
    kept, T = placed_geometry(mech, geom, rows)
    if not kept.visuals:
        return kept, {}, []
    first = visual_trace(kept, T[0], mech.length)
    return kept, first, [visual_frame(kept, t, mech.length) for t in T]
