"""Tests of urdfscrew.formats.mechanism_format: reading and validating the mechanism format.

Every bad input has its own test asserting the message; the good inputs check the parsed
values against the XML written in the test.
"""

from __future__ import annotations

import pytest

import urdfscrew as us
from urdf_builders import joint, link, loop_joint, robot, so101_like
from urdfscrew.formats.mechanism_format import LOOP_JOINT_TYPES, MAX_COORDINATE, read_description


def chain(*extra: str, j1: str | None = None) -> str:
    """base -J1(revolute z)- a -J2(prismatic x)- b, plus extra elements."""
    j1 = j1 or joint("J1", "revolute", "base", "a", xyz="0 0 0.1", axis="0 0 1")
    return robot(link("base"), link("a"), link("b"), j1,
                 joint("J2", "prismatic", "a", "b", xyz="0.2 0 0", axis="1 0 0"), *extra)


def read(text: str | bytes, **kw) -> us.MechanismDescription:
    return read_description(text, "test.urdf", **kw)


# -- good inputs --------------------------------------------------------------------------------
def test_reads_links_joints_loops_and_actuators():
    text = chain(
        '<mechanism base="base" platform="b"/>',
        loop_joint("S", "spherical", "b", "base", xyz1="0.1 0 0", rpy1="0 0 0.5",
                   xyz2="0.3 0 0.1"),
        '<actuator joint="J2"/>',
    )
    d = read(text)
    assert d.source == "test.urdf"
    assert d.links == ("base", "a", "b")
    assert d.root == d.base == "base"
    assert d.platform == "b"
    assert [j.name for j in d.joints] == ["J1", "J2"]
    j1 = d.joint("J1")
    assert (j1.type, j1.parent, j1.child) == ("revolute", "base", "a")
    assert j1.xyz == (0.0, 0.0, 0.1) and j1.axis == (0.0, 0.0, 1.0)
    (lj,) = d.loop_joints
    assert (lj.name, lj.type, lj.link1, lj.link2) == ("S", "spherical", "b", "base")
    assert lj.xyz1 == (0.1, 0.0, 0.0) and lj.rpy1 == (0.0, 0.0, 0.5)
    assert lj.xyz2 == (0.3, 0.0, 0.1) and lj.rpy2 == (0.0, 0.0, 0.0)
    assert lj.axis is None and lj.axis2 is None
    assert d.actuators == ("J2",)
    assert "<loop_joint" in d.urdf  # the text is kept with its extension elements


def test_bytes_input_is_decoded():
    d = read(chain().encode("utf-8"))
    assert d.links == ("base", "a", "b")


def test_axes_are_normalised_and_default_to_x():
    j1 = joint("J1", "revolute", "base", "a", axis="0 3 4")
    d = read(chain(j1=j1))
    assert d.joint("J1").axis == pytest.approx((0.0, 0.6, 0.8))
    d = read(chain(j1=joint("J1", "revolute", "base", "a", axis=None)))
    assert d.joint("J1").axis == (1.0, 0.0, 0.0)  # URDF default


def test_loop_joint_axes_are_normalised():
    text = chain(loop_joint("U", "universal", "b", "base", axis="2 0 0", axis2="0 0 -5"))
    (lj,) = read(text).loop_joints
    assert lj.axis == pytest.approx((1.0, 0.0, 0.0))
    assert lj.axis2 == pytest.approx((0.0, 0.0, -1.0))


def test_mimic_is_read():
    mimic = '<mimic joint="J1" multiplier="-2" offset="0.25"/>'
    text = robot(link("base"), link("a"), link("b"),
                 joint("J1", "revolute", "base", "a", axis="0 0 1"),
                 joint("J2", "revolute", "base", "b", axis="0 0 1", extra=mimic))
    d = read(text)
    assert d.joint("J2").mimic == ("J1", -2.0, 0.25)
    assert d.joint("J1").mimic is None


def test_no_mechanism_element_default_platform_is_the_deepest_movable_leaf():
    # base -J1- a -J2- b -F(fixed)- tool ; base -K1- c. The leaves are tool (2 movable joints
    # above it) and c (1); b has 2 as well but is not a leaf: the tool frame is the platform.
    text = robot(link("base"), link("a"), link("b"), link("tool"), link("c"),
                 joint("J1", "revolute", "base", "a"), joint("J2", "revolute", "a", "b"),
                 joint("F", "fixed", "b", "tool"), joint("K1", "revolute", "base", "c"))
    d = read(text)
    assert d.base == "base"
    assert d.platform == "tool"
    assert read(text, platform="c").platform == "c"


def test_mechanism_without_platform_is_a_linkage():
    d = read(chain('<mechanism base="base"/>'))
    assert d.platform is None


def test_every_loop_joint_type_is_accepted():
    for t in LOOP_JOINT_TYPES:
        text = chain(loop_joint("L", t, "b", "base", axis="0 0 1", axis2="1 0 0"))
        (lj,) = read(text).loop_joints
        assert lj.type == t
        assert (lj.axis is None) == (t in ("spherical", "fixed"))
        assert (lj.axis2 is None) == (t != "universal")


def test_joint_lookup_of_unknown_name():
    with pytest.raises(us.ModelError, match="no tree joint named 'nope'"):
        read(chain()).joint("nope")


# -- bad inputs: XML level ----------------------------------------------------------------------
def test_malformed_xml():
    with pytest.raises(us.ModelError, match=r"test\.urdf: malformed XML"):
        read('<robot name="r"><link name="a"></robot>')


def test_empty_text():
    with pytest.raises(us.ModelError, match="the file is empty"):
        read("   \n")


def test_binary_garbage():
    with pytest.raises(us.ModelError, match="not a text file"):
        read(b"\x89PNG\r\n\x1a\n\xff\xfe\x00\x01garbage")


def test_wrong_root_element():
    with pytest.raises(us.ModelError, match=r"root element is <sdf>; expected <robot>"):
        read('<sdf version="1.6"><model name="m"/></sdf>')


def test_no_links():
    with pytest.raises(us.ModelError, match="has no <link>"):
        read('<robot name="r"></robot>')


def test_link_without_name():
    with pytest.raises(us.ModelError, match="a <link> has no name"):
        read(robot("<link/>"))


# -- bad inputs: tree ---------------------------------------------------------------------------
def test_duplicate_link():
    with pytest.raises(us.ModelError, match="duplicate link name 'a'"):
        read(robot(link("base"), link("a"), link("a"), joint("J", "revolute", "base", "a")))


def test_duplicate_joint():
    text = robot(link("base"), link("a"), link("b"), joint("J", "revolute", "base", "a"),
                 joint("J", "revolute", "a", "b"))
    with pytest.raises(us.ModelError, match="duplicate joint name 'J'"):
        read(text)


def test_missing_parent_link():
    text = robot(link("a"), joint("J", "revolute", "ghost", "a"))
    with pytest.raises(us.ModelError,
                       match="joint 'J': parent link 'ghost' does not exist; links are: a$"):
        read(text)


def test_missing_child_link():
    text = robot(link("base"), joint("J", "revolute", "base", "ghost"))
    with pytest.raises(us.ModelError,
                       match="joint 'J': child link 'ghost' does not exist; links are: base$"):
        read(text)


def test_joint_without_parent_element():
    text = robot(link("base"), link("a"),
                 '<joint name="J" type="revolute"><child link="a"/></joint>')
    with pytest.raises(us.ModelError, match=r"joint 'J' needs <parent link=\.\.\.>"):
        read(text)


def test_link_with_two_parents():
    text = robot(link("base"), link("a"), link("b"), joint("J1", "revolute", "base", "a"),
                 joint("J2", "revolute", "base", "b"), joint("J3", "revolute", "a", "b"))
    with pytest.raises(us.ModelError,
                       match="link 'b' has two parents .joints 'J2' and 'J3'.; close loops"):
        read(text)


def test_cycle_without_root():
    text = robot(link("a"), link("b"), joint("J1", "revolute", "a", "b"),
                 joint("J2", "revolute", "b", "a"))
    with pytest.raises(us.ModelError, match=r"cycle \(no root link\)"):
        read(text)


def test_cycle_beside_the_root():
    text = robot(link("base"), link("a"), link("b"), joint("J1", "revolute", "a", "b"),
                 joint("J2", "revolute", "b", "a"))
    with pytest.raises(us.ModelError, match="the joints form a cycle through link 'a'"):
        read(text)


def test_link_not_connected():
    text = robot(link("base"), link("a"), link("island"), joint("J", "revolute", "base", "a"))
    with pytest.raises(us.ModelError,
                       match="link 'island' is not connected to the tree rooted at 'base'"):
        read(text)


@pytest.mark.parametrize("xyz", ["nan 0 0", "0 inf 0", "0 0 -inf"])
def test_non_finite_xyz(xyz):
    with pytest.raises(us.ModelError, match=r"joint 'J1' origin xyz=.* must be finite"):
        read(chain(j1=joint("J1", "revolute", "base", "a", xyz=xyz)))


def test_non_numeric_xyz():
    with pytest.raises(us.ModelError, match=r"origin xyz='0 zero 0' is not 3 numbers"):
        read(chain(j1=joint("J1", "revolute", "base", "a", xyz="0 zero 0")))


def test_wrong_count_xyz():
    with pytest.raises(us.ModelError, match=r"origin xyz='0 0' must have 3 numbers, has 2"):
        read(chain(j1=joint("J1", "revolute", "base", "a", xyz="0 0")))


def test_huge_xyz():
    with pytest.raises(us.ModelError, match=r"xyz='1e12 0 0' is out of range"):
        read(chain(j1=joint("J1", "revolute", "base", "a", xyz="1e12 0 0")))
    # The bound itself is accepted.
    read(chain(j1=joint("J1", "revolute", "base", "a", xyz=f"{MAX_COORDINATE:g} 0 0")))


def test_non_finite_rpy():
    with pytest.raises(us.ModelError, match=r"origin rpy='0 nan 0' must be finite"):
        read(chain(j1=joint("J1", "revolute", "base", "a", rpy="0 nan 0")))


def test_zero_axis():
    with pytest.raises(us.ModelError, match=r"joint 'J1' axis='0 0 0' is a zero vector"):
        read(chain(j1=joint("J1", "revolute", "base", "a", axis="0 0 0")))


def test_zero_axis_of_fixed_joint_is_ignored():
    text = robot(link("base"), link("a"),
                 '<joint name="F" type="fixed"><parent link="base"/><child link="a"/>'
                 '<axis xyz="0 0 0"/></joint>')
    assert read(text).joint("F").type == "fixed"


def test_unknown_joint_type():
    with pytest.raises(us.ModelError,
                       match="joint 'J1' has type 'ball'; expected one of revolute, continuous,"
                             " prismatic, fixed"):
        read(chain(j1=joint("J1", "ball", "base", "a")))


def test_urdf_planar_joint_refused():
    with pytest.raises(us.ModelError,
                       match="joint 'J1': URDF planar joints are not supported.*planar"
                             " <loop_joint>"):
        read(chain(j1=joint("J1", "planar", "base", "a", axis="0 0 1")))


def test_floating_joint_inside_the_tree_refused():
    text = robot(link("base"), link("a"), link("b"), joint("J1", "revolute", "base", "a"),
                 joint("J2", "floating", "a", "b"))
    with pytest.raises(us.ModelError, match="joint 'J2': floating joints are not supported"
                       " inside the tree"):
        read(text)


def test_free_flyer_root_joint_is_dropped_with_a_warning():
    # world -FF(floating)- base -J1- a -J2- b: the free flyer moves everything together; the
    # mechanism is the same relative to 'base', which becomes the root and the base.
    d = read(chain('<mechanism base="world" platform="b"/>', j1=None).replace(
        "<robot name=\"t\">", '<robot name="t"><link name="world"/>'
        '<joint name="FF" type="floating"><parent link="world"/><child link="base"/></joint>'))
    assert (d.root, d.base, d.platform) == ("base", "base", "b")
    assert "world" not in d.links and "FF" not in [j.name for j in d.joints]
    assert d.warnings[0].startswith("the floating joint 'FF' (world -> base) is a free-flyer"
                                    " base: it and 'world' are dropped")
    mech = us.Mechanism.from_description(d)
    assert mech.free_joints == ["J1", "J2"]


def test_mimic_of_missing_joint():
    mimic = '<mimic joint="ghost"/>'
    text = robot(link("base"), link("a"), joint("J", "revolute", "base", "a", extra=mimic))
    with pytest.raises(us.ModelError,
                       match="joint 'J' mimics 'ghost', which the file does not have"):
        read(text)


def test_mimic_on_a_fixed_joint_is_ignored_with_a_warning():
    # URDF gives a fixed joint no coordinate, so a <mimic> on it has nothing to set: urdfdom
    # drops it, and so do we (talos_reduced.urdf's gripper joints are written this way).
    mimic = '<mimic joint="J1" multiplier="2" offset="0.1"/>'
    text = robot(link("base"), link("a"), link("b"),
                 joint("J1", "revolute", "base", "a", axis="0 0 1"),
                 joint("F", "fixed", "a", "b", xyz="0.3 0 0", extra=mimic))
    d = read(text)
    assert d.joint("F").mimic is None
    (warning,) = [w for w in d.warnings if "mimic" in w]
    assert "'F'" in warning and "\n" not in warning
    mech = us.Mechanism.from_description(d)
    assert mech.mimic == {} and mech.free_joints == ["J1"]
    q = mech.reference_q()                 # raised UsageError "unknown joint 'F'" before
    assert q.shape == (1,) and q[0] == 0.0  # neutral revolute; F has no coordinate


def test_mimic_of_fixed_joint():
    mimic = '<mimic joint="F"/>'
    text = robot(link("base"), link("a"), link("b"), joint("F", "fixed", "base", "a"),
                 joint("J", "revolute", "a", "b", extra=mimic))
    with pytest.raises(us.ModelError, match="joint 'J' mimics 'F'"):
        read(text)


# -- bad inputs: loop joints --------------------------------------------------------------------
def test_loop_joint_missing_link():
    text = chain(loop_joint("S", "spherical", "b", "ghost"))
    # chain() writes the links base, a, b (in that order): the valid names, listed.
    with pytest.raises(us.ModelError, match="loop_joint 'S': link2 link 'ghost' does not exist;"
                       " links are: base, a, b$"):
        read(text)
    with pytest.raises(us.ModelError, match="link1 link 'ghost' does not exist; links are: "):
        read(chain(loop_joint("S", "spherical", "ghost", "b")))


def test_loop_joint_without_link_element():
    text = chain('<loop_joint name="S" type="spherical"><link1 link="b"/></loop_joint>')
    with pytest.raises(us.ModelError, match=r"loop_joint 'S' needs <link2 link=\.\.\."):
        read(text)


def test_loop_joint_unknown_type():
    text = chain(loop_joint("S", "ball", "b", "base"))
    with pytest.raises(us.ModelError,
                       match="loop_joint 'S' has type 'ball'; expected one of revolute,"):
        read(text)


@pytest.mark.parametrize("t", ["revolute", "continuous", "prismatic", "cylindrical",
                               "universal", "planar"])
def test_loop_joint_missing_axis(t):
    text = chain(loop_joint("L", t, "b", "base", axis2="1 0 0"))
    with pytest.raises(us.ModelError, match=f"loop_joint 'L' of type {t} needs <axis xyz"):
        read(text)


def test_loop_joint_missing_axis2():
    text = chain(loop_joint("U", "universal", "b", "base", axis="0 0 1"))
    with pytest.raises(us.ModelError, match="loop_joint 'U' of type universal needs <axis2"):
        read(text)


def test_loop_joint_zero_axis():
    text = chain(loop_joint("R", "revolute", "b", "base", axis="0 0 0"))
    with pytest.raises(us.ModelError, match="loop_joint 'R' axis='0 0 0' is a zero vector"):
        read(text)


def test_loop_joint_bad_frame_numbers():
    text = chain(loop_joint("S", "spherical", "b", "base", xyz1="0 nan 0"))
    with pytest.raises(us.ModelError, match="loop_joint 'S' link1 xyz='0 nan 0' must be finite"):
        read(text)


def test_loop_joint_to_itself():
    text = chain(loop_joint("S", "spherical", "b", "b"))
    with pytest.raises(us.ModelError, match="loop_joint 'S' joins link 'b' to itself"):
        read(text)


def test_loop_joint_name_clash_with_tree_joint():
    text = chain(loop_joint("J1", "spherical", "b", "base"))
    with pytest.raises(us.ModelError, match="loop_joint name 'J1' is already used"):
        read(text)


def test_loop_joint_without_name():
    text = chain('<loop_joint type="spherical"><link1 link="b"/><link2 link="base"/>'
                 "</loop_joint>")
    with pytest.raises(us.ModelError, match="a <loop_joint> has no name"):
        read(text)


# -- bad inputs: mechanism and actuators --------------------------------------------------------
def test_mechanism_missing_base():
    with pytest.raises(us.ModelError,
                       match="<mechanism> base link 'ground' does not exist; links are: base,"
                             " a, b"):
        read(chain('<mechanism base="ground" platform="b"/>'))


def test_mechanism_missing_platform():
    with pytest.raises(us.ModelError, match="<mechanism> platform link 'top' does not exist"):
        read(chain('<mechanism base="base" platform="top"/>'))


def test_mechanism_base_not_root():
    with pytest.raises(us.ModelError, match="<mechanism> base 'a' moves relative to the URDF"
                       " root 'base'"):
        read(chain('<mechanism base="a" platform="b"/>'))


def test_platform_is_base():
    with pytest.raises(us.ModelError, match="the platform 'base' cannot be the base"):
        read(chain('<mechanism base="base" platform="base"/>'))


def test_two_mechanism_elements():
    with pytest.raises(us.ModelError, match="more than one <mechanism>"):
        read(chain('<mechanism base="base"/>', '<mechanism base="base"/>'))


def test_actuator_missing_joint():
    with pytest.raises(us.ModelError,
                       match="<actuator joint='J9'>: expected a movable, non-mimic tree joint"):
        read(chain('<actuator joint="J9"/>'))


def test_actuator_on_loop_joint():
    text = chain(loop_joint("S", "spherical", "b", "base"), '<actuator joint="S"/>')
    with pytest.raises(us.ModelError, match="<actuator joint='S'>: expected a movable"):
        read(text)


def test_actuator_listed_twice():
    with pytest.raises(us.ModelError, match="<actuator joint='J1'> is listed twice"):
        read(chain('<actuator joint="J1"/>', '<actuator joint="J1"/>'))


def test_error_carries_its_source():
    with pytest.raises(us.ModelError) as info:
        read("")
    assert info.value.source == "test.urdf"
    assert str(info.value).startswith("test.urdf: ")


# -- platform and base chosen by the user (--platform / --base) --------------------------------
def test_default_platform_of_a_serial_arm_is_named_in_a_warning():
    d = read(so101_like())
    assert (d.base, d.platform) == ("base", "jaw")
    assert len(d.warnings) == 1
    assert "the platform is 'jaw'" in d.warnings[0] and "--platform" in d.warnings[0]


def test_platform_option_overrides_the_default_and_the_file():
    d = read(so101_like(), platform="gripper")
    assert d.platform == "gripper" and d.warnings == ()
    # and the file's <mechanism platform>: the user's choice wins
    d = read(chain('<mechanism base="base" platform="b"/>'), platform="a")
    assert d.platform == "a"
    # a <mechanism> without platform is a linkage unless the user names one
    assert read(chain('<mechanism base="base"/>')).platform is None
    assert read(chain('<mechanism base="base"/>'), platform="b").platform == "b"


def test_base_may_be_a_link_fixed_to_the_root():
    # world -F(fixed)- base -J1- a -J2- b: 'base' is the same rigid body as the root 'world'.
    text = robot(link("world"), link("base"), link("a"), link("b"),
                 joint("F", "fixed", "world", "base"),
                 joint("J1", "revolute", "base", "a", axis="0 0 1"),
                 joint("J2", "revolute", "a", "b", axis="0 0 1"))
    d = read(text, base="base")
    assert (d.root, d.base, d.platform) == ("world", "base", "b")
    mech = us.Mechanism.from_description(d)
    assert mech.graph.base == 0  # the universe body: the base does not move


def test_moving_base_refused_with_the_joints_between_and_the_accepted_links():
    with pytest.raises(us.UsageError, match=r"base 'a' moves relative to the URDF root 'base'"
                       r" \(through joint\(s\) J1\); the base must be the root or a link fixed"
                       r" to it \(base\)"):
        read(chain(), base="a")
    with pytest.raises(us.ModelError, match="<mechanism> base 'b' moves relative to the URDF"
                       r" root 'base' \(through joint\(s\) J1, J2\)"):
        read(chain('<mechanism base="b"/>'))


@pytest.mark.parametrize("kw", [{"platform": "ghost"}, {"base": "ghost"}])
def test_unknown_chosen_link_is_a_usage_error_listing_the_links(kw):
    role = next(iter(kw))
    with pytest.raises(us.UsageError, match=f"the {role} link 'ghost' you gave is not a link"
                       " of test.urdf; links are: base, a, b"):
        read(chain(), **kw)


def test_chosen_platform_equal_to_base_is_a_usage_error():
    with pytest.raises(us.UsageError, match="the platform 'base' cannot be the base; choose two"
                       " different links"):
        read(chain(), platform="base")
    with pytest.raises(us.UsageError, match="the platform 'a' cannot be the base"):
        read(robot(link("base"), link("a"), joint("F", "fixed", "base", "a")),
             platform="a", base="a")


def test_empty_platform_choice_means_a_linkage():
    # --no-platform: no platform, no default, no warning, whatever the file says.
    assert read(so101_like(), platform="").platform is None
    assert read(so101_like(), platform="").warnings == ()
    assert read(chain('<mechanism base="base" platform="b"/>'), platform="").platform is None


def limited(lower: str | None, upper: str | None, jtype: str = "revolute") -> str:
    """The chain with J1's <limit> bounds given (None: the attribute left out)."""
    bounds = "".join(f' {k}="{v}"' for k, v in (("lower", lower), ("upper", upper)) if v)
    j1 = (f'<joint name="J1" type="{jtype}"><parent link="base"/><child link="a"/>'
          f'<axis xyz="0 0 1"/><limit{bounds} effort="1" velocity="1"/></joint>')
    return chain(j1=j1)


@pytest.mark.parametrize("lower, upper, jtype, shown", [
    ("3", "-3", "revolute", "lower 3 > upper -3"),
    ("0.1", "-0.1", "prismatic", "lower 0.1 > upper -0.1"),
    (None, "-0.5", "revolute", "lower 0 > upper -0.5"),  # URDF's default lower is 0
])
def test_limit_lower_above_upper_is_refused(lower, upper, jtype, shown):
    # Issue 22: <limit lower="3" upper="-3"> was analysed without a word. No URDF of
    # example-robot-data has one (its 83 plain files were checked when this was written).
    with pytest.raises(us.ModelError, match=f"joint 'J1': <limit> {shown}; expected lower"
                       " <= upper") as info:
        read(limited(lower, upper, jtype))
    assert info.value.source == "test.urdf"


@pytest.mark.parametrize("lower, upper", [("0", "0"), ("-1", "1"), ("-1e10", "1e10"),
                                          ("abc", "1")])
def test_ordered_equal_huge_or_unreadable_limits_are_left_as_they_are(lower, upper):
    # Equal bounds are common in real files; a bound that is not a plain number is urdfdom's
    # to refuse (the reader leaves it).
    assert read(limited(lower, upper)).joint("J1").type == "revolute"
