"""Tests of urdfscrew.mechanism.pinocchio_adapter against Pinocchio's own Jacobians."""

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.mechanism import pinocchio_adapter as pa

INERTIAL = (
    '<inertial><mass value="1"/>'
    '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>'
)
LIMIT = '<limit lower="-3" upper="3" effort="1" velocity="1"/>'
URDF = f"""<robot name="two">
  <link name="base"/>
  <link name="a">{INERTIAL}</link>
  <link name="b">{INERTIAL}</link>
  <joint name="r" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0.5 0.2 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    {LIMIT}</joint>
  <joint name="p" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 1 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    {LIMIT}</joint>
</robot>"""


def test_jacobian_columns_are_plucker_lines_and_couples():
    model = pin.buildModelFromXML(URDF)
    data = model.createData()
    q = np.array([np.pi / 2, 0.3])
    pin.computeJointJacobians(model, data, q)
    twists = pa.twists_from_jacobian(data.J)
    # Revolute about z through (0.5, 0.2, 0): the line (0,0,1 ; r×s) = (0,0,1 ; 0.2,-0.5,0).
    np.testing.assert_allclose(twists[0], us.line([0, 0, 1], [0.5, 0.2, 0]).vector, atol=1e-12)
    # Prismatic along the joint's x, rotated by 90° about z: a couple along y.
    np.testing.assert_allclose(twists[1], us.couple([0, 1, 0]).vector, atol=1e-12)


def test_motion_round_trip_and_force_order():
    m = pin.Motion(np.array([1.0, 2, 3]), np.array([4.0, 5, 6]))  # linear (1,2,3), angular (4,5,6)
    tw = pa.twist_from_motion(m)
    np.testing.assert_allclose(tw.s, [4, 5, 6])
    np.testing.assert_allclose(tw.s0, [1, 2, 3])
    np.testing.assert_allclose(pa.motion_vector_from_twist(tw), m.vector)
    f = pin.Force(np.array([1.0, 0, 0]), np.array([0.0, 0, 2]))
    w = pa.wrench_from_force(f)
    np.testing.assert_allclose(w.vector, [1, 0, 0, 0, 0, 2])
    np.testing.assert_allclose(pa.force_vector_from_wrench(w), f.vector)


def test_virtual_power_matches_reciprocal_product():
    # Pinocchio's Force·Motion (power) equals the reciprocal product of wrench and twist.
    rng = np.random.default_rng(3)
    for _ in range(20):
        m, f = pin.Motion(rng.normal(size=6)), pin.Force(rng.normal(size=6))
        power = float(f.vector @ m.vector)
        rp = us.reciprocal_product(pa.wrench_from_force(f), pa.twist_from_motion(m))
        assert rp == pytest.approx(power)


def test_batch_and_inverse():
    rng = np.random.default_rng(0)
    jac = rng.normal(size=(6, 4))
    tw = pa.twists_from_jacobian(jac)
    np.testing.assert_allclose(pa.jacobian_from_twists(tw), jac)
    batch = pa.twists_from_jacobian(rng.normal(size=(3, 6, 4)))
    assert batch.shape == (3, 4, 6)
    with pytest.raises(us.ScrewError, match=r"shape \(6, n\)"):
        pa.twists_from_jacobian(np.zeros((5, 3)))


# -- what a Pinocchio joint is ---------------------------------------------------------------
A = np.array([0.0, 0.6, 0.8])
B = np.array([1.0, 0.0, 0.0])
#: Each joint class with its type, written by hand (URDF: revolute -> R*, continuous -> RUB*,
#: prismatic -> P*, floating -> FreeFlyer, planar -> Planar).
KINDS = [
    (pin.JointModelRX(), "revolute", (1, 0, 0)), (pin.JointModelRY(), "revolute", (0, 1, 0)),
    (pin.JointModelRZ(), "revolute", (0, 0, 1)), (pin.JointModelPX(), "prismatic", (1, 0, 0)),
    (pin.JointModelPY(), "prismatic", (0, 1, 0)), (pin.JointModelPZ(), "prismatic", (0, 0, 1)),
    (pin.JointModelRevoluteUnaligned(*(2 * A)), "revolute", tuple(A)),
    (pin.JointModelPrismaticUnaligned(*(2 * A)), "prismatic", tuple(A)),
    (pin.JointModelRUBX(), "revolute", None), (pin.JointModelRUBZ(), "revolute", None),
    (pin.JointModelRevoluteUnboundedUnaligned(), "revolute", None),
    (pin.JointModelPlanar(), "planar", None), (pin.JointModelTranslation(), "translation", None),
    (pin.JointModelSpherical(), "spherical", None),
    (pin.JointModelSphericalZYX(), "spherical", None),
    (pin.JointModelFreeFlyer(), "floating", None),
    (pin.JointModelComposite(), "other", None),
]
if hasattr(pin, "JointModelHX"):
    KINDS += [(pin.JointModelHX(0.5), "helical", None),
              (pin.JointModelHelicalUnaligned(A, 0.5), "helical", None)]
if hasattr(pin, "JointModelUniversal"):
    KINDS += [(pin.JointModelUniversal(B, A), "universal", None)]


def _motion_subspace(joint) -> tuple[int, np.ndarray]:
    """(nq, S) of ``joint`` at its neutral q: S (6, nv), rows (v ; ω), from Pinocchio."""
    model = pin.Model()
    model.addJoint(0, joint, pin.SE3.Identity(), "j")
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    return model.joints[1].nq, np.asarray(data.joints[1].S).reshape(6, model.joints[1].nv)


def _kind_from_motion(joint) -> tuple[str | None, tuple | None]:
    """Revolute / prismatic read off the motion subspace (None for any other joint)."""
    nq, s = _motion_subspace(joint)
    if s.shape[1] != 1 or np.allclose(s, 0.0):  # (a default unaligned joint has no axis)
        return None, None
    v, w = s[:3, 0], s[3:, 0]
    if np.allclose(w, 0.0):
        return "prismatic", tuple(v / np.linalg.norm(v)) if nq == 1 else None
    if np.allclose(v, 0.0):
        return "revolute", tuple(w / np.linalg.norm(w)) if nq == 1 else None
    return None, None  # helical: both parts


@pytest.mark.parametrize(("joint", "kind", "axis"), KINDS,
                         ids=[type(j).__name__ for j, _, _ in KINDS])
def test_joint_kind_by_class(joint, kind, axis):
    got = pa.joint_kind(joint)
    assert got.type == kind and got.type in pa.JOINT_TYPES
    if axis is None:
        assert got.axis is None
    else:
        np.testing.assert_allclose(got.axis, axis, atol=1e-15)
    assert pa.joint_kind(pin.JointModel(joint)) == got  # model.joints[j] is this wrapper
    # Pinocchio's own motion subspace agrees on every revolute and prismatic joint
    if kind in ("revolute", "prismatic"):
        assert _kind_from_motion(joint)[0] == kind
        if axis is not None:
            np.testing.assert_allclose(_kind_from_motion(joint)[1], axis, atol=1e-12)


def test_a_planar_joint_is_not_prismatic():
    # The rule it replaces, shortname().startswith("JointModelP"), took JointModelPlanar
    # (x, y, θ) for a prismatic joint.
    assert pa.joint_kind(pin.JointModelPlanar()).type == "planar"


def test_every_one_freedom_joint_class_of_this_pinocchio_is_known():
    # A Pinocchio release that adds a revolute or prismatic class must fail here, not be
    # scaled as an angle in silence: every default-constructible class with one freedom and a
    # pure rotation or translation is typed as its motion subspace says.
    for name in dir(pin):
        cls = getattr(pin, name)
        if not (isinstance(cls, type) and name.startswith("JointModel")):
            continue
        try:
            joint = cls()
            model = pin.Model()
            model.addJoint(0, joint, pin.SE3.Identity(), "j")
        except Exception:  # not a joint model, or needs arguments
            continue
        if model.joints[1].nv != 1:  # (an empty composite joint has none)
            continue
        kind, _ = _kind_from_motion(joint)
        got = pa.joint_kind(joint).type
        if kind == "prismatic":
            assert got == "prismatic", name
        elif kind == "revolute":  # (a helical joint of pitch 0, HX's default, turns only)
            assert got in ("revolute", "helical"), name


def test_coordinate_scales_follow_the_joint_kind():
    # One joint of each one-freedom kind a mechanism may hold: L for the prismatic ones only.
    from urdfscrew.closure.freedoms import coordinate_scales

    model = pin.Model()
    model.addBodyFrame("ground", 0, pin.SE3.Identity(), 0)
    parent = 0
    joints = [pin.JointModelRX(), pin.JointModelPrismaticUnaligned(*A), pin.JointModelRUBZ(),
              pin.JointModelPY()]
    for k, joint in enumerate(joints):
        parent = model.addJoint(parent, joint, pin.SE3(np.eye(3), np.array([0.3, 0.0, 0.0])),
                                f"j{k}")
        model.appendBodyToJoint(parent, pin.Inertia.FromSphere(1.0, 0.05), pin.SE3.Identity())
        model.addBodyFrame(f"b{k}", parent, pin.SE3.Identity(), 0)
    mech = us.Mechanism.from_pinocchio(model, [], "ground", f"b{len(joints) - 1}")
    L = mech.length
    np.testing.assert_array_equal(coordinate_scales(mech), [1.0, L, 1.0, L])
    np.testing.assert_array_equal(coordinate_scales(mech, held=("j1",)), [1.0, 1.0, L])


def test_console_errors_whatever_the_logger_format():
    # console_bridge (urdfdom's logger) today: "Error:   MSG" then "   at line N in FILE".
    today = ("Error:   Joint [R2] is of type REVOLUTE but it does not specify limits\n"
             "         at line 607 in /project/urdfdom/urdf_parser/src/joint.cpp\n"
             "Error:   joint xml is not initialized correctly\n"
             "         at line 243 in /project/urdfdom/urdf_parser/src/model.cpp\n")
    assert pa.console_errors(today) == (
        "Joint [R2] is of type REVOLUTE but it does not specify limits",
        "joint xml is not initialized correctly")
    # other spellings of the same level, and one message twice
    other = ("ERROR: first\n[error] second\n[ERROR] [1700000000.25]: third\n"
             "FATAL: fourth\n  Error: second\n")
    assert pa.console_errors(other) == ("first", "second", "third", "fourth")
    # no level marker, but a failure in words
    assert pa.console_errors("Could not parse inertial element for Link [a]\n") == (
        "Could not parse inertial element for Link [a]",)
    # warnings and notes are no errors, even when they mention one
    assert pa.console_errors("Warning: an invalid value was replaced\nInfo: read 3 links\n"
                             "parsed robot 'r'\n") == ()


def test_urdf_that_urdfdom_rejects_is_refused_in_one_line():
    # A mass that is no number: urdfdom reports it and still builds a model (zero inertia).
    bad = URDF.replace('<mass value="1"/>', '<mass value="abc"/>', 1)
    built = pa.model_from_urdf_xml(bad)
    assert built.errors
    with pytest.raises(us.ModelError) as info:
        us.Mechanism.from_urdf_string(bad, "m.urdf")
    msg = str(info.value)
    assert msg.startswith("m.urdf: Pinocchio cannot read the URDF: ") and "\n" not in msg


def test_an_error_in_another_console_format_is_still_refused(monkeypatch):
    # If urdfdom's logger changes its format, an error it prints must not pass as a warning.
    import os

    real = pin.buildModelFromXML

    def build(text):
        os.write(2, b"[ERROR] [1700000000.25]: Link [a]: something is wrong\n")
        return real(text)

    monkeypatch.setattr(pin, "buildModelFromXML", build)
    with pytest.raises(us.ModelError) as info:
        us.Mechanism.from_urdf_string(URDF, "m.urdf")
    msg = str(info.value)
    assert msg.startswith("m.urdf: Pinocchio cannot read the URDF: ") and "Link [a]" in msg


def test_a_mimic_the_model_lacks_is_a_model_error_at_load():
    # A description whose mimic joint Pinocchio's model has no joint for (a fixed joint has
    # none): an error of the file, so a ModelError when the mechanism is built, never the
    # UsageError "unknown joint" that blames the user when the drawn configuration is asked.
    import dataclasses

    from urdfscrew.formats.mechanism_format import read_description

    text = URDF.replace('<joint name="p" type="prismatic">', '<joint name="p" type="fixed">')
    desc = read_description(text, "m.urdf")
    joints = tuple(dataclasses.replace(j, mimic=("r", 1.0, 0.0)) if j.name == "p" else j
                   for j in desc.joints)
    with pytest.raises(us.ModelError, match="joint 'p' mimics 'r'.* has no joint 'p'") as info:
        us.Mechanism.from_description(dataclasses.replace(desc, joints=joints))
    assert str(info.value).startswith("m.urdf: ") and "\n" not in str(info.value)
    model = pin.buildModelFromXML(URDF)
    joints = [dataclasses.replace(j, mimic=("ghost", 2.0, 0.5)) if j.name == "p" else j
              for j in us.Mechanism.from_urdf_string(URDF).description.joints]
    with pytest.raises(us.ModelError, match="has no joint 'ghost'"):
        pa.model_mimics(model, joints, "m.urdf")
    joints[1] = dataclasses.replace(joints[1], mimic=("r", 2.0, 0.5))
    assert pa.model_mimics(model, joints, "m.urdf") == {"p": ("r", 2.0, 0.5)}
