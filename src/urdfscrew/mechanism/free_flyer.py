"""Free-flyer bases: a floating root joint is no motion of the mechanism, so it is locked.

Legged robots are described floating: a URDF ``world -floating- pelvis`` joint
(:func:`urdfscrew.formats.mechanism_format.read_description` drops it with its world link) or an
MJCF free joint, which a reader turns into Pinocchio's ``JointModelFreeFlyer``; this module locks
the latter.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin

from ..errors import ModelError
from ..formats.mechanism_format import MechanismDescription
from .pinocchio_adapter import joint_kind


def lock_free_flyer(model: pin.Model, desc: MechanismDescription
                     ) -> tuple[pin.Model, MechanismDescription]:
    """A model without its free-flyer root joint, locked at the drawn placement.

    A free flyer (a floating base: six freedoms of the whole robot) is no motion of the
    mechanism: every relative motion is the same with the floating body held. So one free
    flyer whose parent is the world is locked (``pin.buildReducedModel``) where ``desc.drawn_q``
    puts it (neutral if None): the floating body becomes part of the world body and the
    mechanism is analysed relative to it. The description's ``drawn_q`` loses the joint's 7
    coordinates and its warnings say what was done.

    Raises:
        ModelError: a free flyer inside the tree, or several free flyers (independent floating
            bodies cannot all be held by one base).
    """
    free = [j for j in range(1, model.njoints)
            if joint_kind(model.joints[j]).type == "floating"]
    if not free:
        return model, desc
    names = [model.names[j] for j in free]
    if len(free) > 1:
        raise ModelError(f"{len(free)} free joints ({', '.join(names)}): only one free-flyer"
                         " base is supported (it is locked; independent floating bodies are"
                         " not one mechanism)", desc.source)
    j = free[0]
    if model.parents[j] != 0:
        raise ModelError(f"free joint '{names[0]}' is inside the tree; only a free-flyer base"
                         " (its parent the world) is supported", desc.source)
    q = pin.neutral(model) if desc.drawn_q is None else np.asarray(desc.drawn_q, dtype=float)
    reduced = pin.buildReducedModel(model, [j], q)
    iq = model.joints[j].idx_q
    drawn = None if desc.drawn_q is None else tuple(np.delete(q, range(iq, iq + 7)).tolist())
    note = (f"the free joint '{names[0]}' is a free-flyer base: it is locked at its drawn"
            " placement and the mechanism is analysed relative to the floating body (a free"
            " flyer moves the whole robot, no motion of the mechanism)")
    return reduced, replace(desc, drawn_q=drawn, warnings=(*desc.warnings, note))
