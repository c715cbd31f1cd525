"""Pinocchio's own closure constraints (``pin.RigidConstraintModel``) as loop joints.

Robotics code that already holds a Pinocchio model and its constraint models (as
example-parallel-robots' loader and toolbox-parallel-robots build them: one
``RigidConstraintModel(CONTACT_3D or CONTACT_6D, model, joint1, placement1, joint2, placement2,
LOCAL)`` per closure) passes them to :meth:`urdfscrew.mechanism.mechanism.Mechanism.from_pinocchio`.
``CONTACT_3D`` (the two placements' origins coincide) becomes a ``spherical`` loop joint,
``CONTACT_6D`` (the two frames coincide) a ``fixed`` one, between the BODY frames (links) of
the two joints, the placements re-expressed in those link frames. The constraint's reference
frame (LOCAL, LOCAL_WORLD_ALIGNED, WORLD) says how its error is expressed, not where the loop
closes, so it does not matter here.
"""

from __future__ import annotations

from collections.abc import Sequence

import pinocchio as pin

from ..errors import UsageError
from ..formats.mechanism_format import LoopJointSpec


def _body_of_joint(model: pin.Model, joint: int) -> pin.Frame:
    for f in model.frames:
        if f.type == pin.FrameType.BODY and f.parentJoint == joint:
            return f
    raise UsageError(f"joint '{model.names[joint]}' carries no BODY frame (link); a closure"
                     " needs a link on each side")


def spec_from_constraint(model: pin.Model, cm: object, k: int, names: set[str]
                          ) -> LoopJointSpec:
    """The loop joint of a ``pin.RigidConstraintModel`` (module docstring).

    Args:
        model: the Pinocchio model the constraint refers to.
        cm: the constraint model.
        k: its index (for the default name ``constraint<k>``).
        names: the names already used (joints, earlier constraints).

    Raises:
        UsageError: not a constraint model, another type than CONTACT_3D/6D, a desired
            placement other than the identity, a name already used, a joint id outside the
            model or a joint without a BODY frame.
    """
    kinds = {pin.ContactType.CONTACT_3D: "spherical", pin.ContactType.CONTACT_6D: "fixed"}
    if not isinstance(cm, pin.RigidConstraintModel):
        raise UsageError(f"loop joint {k}: expected a LoopJointSpec or a"
                         f" pinocchio.RigidConstraintModel, got {type(cm).__name__}")
    name = cm.name or f"constraint{k}"
    if cm.type not in kinds:
        raise UsageError(f"constraint '{name}' has type {cm.type}; expected CONTACT_3D"
                         " (spherical) or CONTACT_6D (fixed)")
    if not cm.desired_contact_placement.isIdentity():
        raise UsageError(f"constraint '{name}' has a desired_contact_placement other than the"
                         " identity; put the offset into joint2_placement")
    if name in names:
        raise UsageError(f"constraint name '{name}' is already used by a joint or a"
                         " constraint; give the constraint models distinct names")
    sides = []
    for joint, plc in ((cm.joint1_id, cm.joint1_placement), (cm.joint2_id, cm.joint2_placement)):
        if not 0 <= joint < model.njoints:
            raise UsageError(f"constraint '{name}': joint id {joint} is not a joint of the"
                             f" model (0 .. {model.njoints - 1})")
        body = _body_of_joint(model, joint)
        rel = body.placement.inverse() * plc
        sides.append((body.name, tuple(float(x) for x in rel.translation),
                      tuple(float(x) for x in pin.rpy.matrixToRpy(rel.rotation))))
    (l1, x1, r1), (l2, x2, r2) = sides
    return LoopJointSpec(name, kinds[cm.type], l1, x1, r1, l2, x2, r2)


def loop_joint_specs(model: pin.Model, loop_joints: Sequence[object]
                     ) -> tuple[list[LoopJointSpec], bool]:
    """The loop joints given to :meth:`Mechanism.from_pinocchio` as :class:`LoopJointSpec`.

    Returns:
        ``(specs, converted)``: each :class:`LoopJointSpec` kept as it is and each
        ``pin.RigidConstraintModel`` converted by :func:`spec_from_constraint` (a unique name
        each); ``converted`` is True when at least one constraint model was given.
    """
    specs: list[LoopJointSpec] = []
    given = False
    names = set(model.names)
    for k, lj in enumerate(loop_joints):
        if isinstance(lj, LoopJointSpec):
            specs.append(lj)
            continue
        specs.append(spec_from_constraint(model, lj, k, names))
        names.add(specs[-1].name)
        given = True
    return specs, given
