"""Where each named link is: world placements of links over many configurations.

For drawing a link's own geometry (its visuals) where the link is. A URDF link is a Pinocchio
body frame (links joined by fixed joints are frames of one body); an MJCF body likewise.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin


def link_frame_ids(model: pin.Model, links: Sequence[str]) -> dict[str, int]:
    """Pinocchio frame id of each link that is a frame of ``model`` (body frames first)."""
    out: dict[str, int] = {}
    for name in dict.fromkeys(links):
        if model.existFrame(name, pin.FrameType.BODY):
            out[name] = int(model.getFrameId(name, pin.FrameType.BODY))
        elif model.existFrame(name):
            out[name] = int(model.getFrameId(name))
    return out


def link_placements(model: pin.Model, qs: np.ndarray, links: Sequence[str]
                    ) -> tuple[np.ndarray, tuple[str, ...]]:
    """World placements of ``links`` at each configuration.

    Args:
        model: the Pinocchio model.
        qs: shape (k, nq), configurations; a row with NaN gives NaN placements.
        links: link names.

    Returns:
        (T, missing): shape (k, len(links), 4, 4), homogeneous transforms world <- link (NaN
        for a link that is not a frame of the model, or a row not assembled); the names that are
        not frames of the model.
    """
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    ids = link_frame_ids(model, links)
    out = np.full((len(qs), len(links), 4, 4), np.nan)
    data = model.createData()
    for k, q in enumerate(qs):
        if not np.all(np.isfinite(q)):
            continue
        pin.framesForwardKinematics(model, data, q)
        for i, name in enumerate(links):
            if name in ids:
                out[k, i] = data.oMf[ids[name]].homogeneous
    return out, tuple(n for n in dict.fromkeys(links) if n not in ids)
