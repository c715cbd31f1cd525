"""A generated corpus of malformed inputs for urdfscrew, and a driver running them in one process.

Every case is *generated* by mutating a valid base (the rendered 3-RPS, 3-UPU and 3-RRR URDFs,
the bundled ``.urdf.xacro`` sources, or a valid command line): each generator walks the joints,
links, attributes or byte offsets of its base, so the corpus grows with the bases. A case
records the files to write, the command line, the exit code urdfscrew must give (2 usage, 1
input or analysis failure), the substrings its one-line message must contain (the file or
argument at fault, the element, what is accepted), and how the library is called on the same
input (``lib``; None for argparse-only errors).

``python tests/bad_inputs.py`` is the driver used by test_bad_input.py: it reads
``{"root": DIR, "cases": [[id, argv], ...]}`` on stdin and, for each case, sets a fresh
``sys.argv`` and calls ``urdfscrew.cli.main.main()`` (the code path of ``python -m urdfscrew``) with
file descriptors 1 and 2 redirected, so that output written by native code (urdfdom) is caught
too; it prints one JSON line per case: ``{"id", "code", "stdout", "stderr", "seconds"}``.
"""

from __future__ import annotations

import functools
import gzip
import os
import random
import re
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

#: Where the bundled models live (the source tree; the tests run from it).
MODELS = Path(__file__).resolve().parents[1] / "models"
#: A pose path and a figure path that are valid, for sweep/draw variants.
SWEEP_OK = ("--from-pose", "0", "0", "0.35", "0", "0", "0", "--to-pose", "0", "0", "0.36", "0",
            "0", "0", "--steps", "2", "--quiet")
NO_FIN = ("--no-finite",)


@dataclass(frozen=True)
class Case:
    """One malformed input.

    Attributes:
        id: unique, ``category/detail``.
        category: the kind of fault (the subprocess sample takes a few of each).
        argv: the command line after ``urdfscrew``; ``{dir}`` stands for the case folder.
        code: the exit code urdfscrew must give.
        names: substrings the error message must contain (``{dir}`` substituted).
        files: (relative path, bytes) to write into the case folder; a ``None`` content makes
            a directory, ``b"<copy models>"`` copies the bundled models folder there.
        lib: ``lib(case_dir)`` calls the library on the same input and must raise; None when
            the fault exists only on the command line (argparse types, conflicts).
        same_message: the library message must equal the CLI's (the load path).
        chmod: a relative path to ``chmod 000``.
        absent: text that must appear nowhere in the output (the content of a file a hostile
            model reaches for, the data a bomb would expand).
        not_written: relative paths a hostile payload would create: they must not exist after.
        max_seconds: the time the case may take in the driver (hostile inputs; their memory
            bounds are checked in subprocesses by tests/formats/test_xacro_rendering.py and
            test_epr.py).
    """

    id: str
    category: str
    argv: tuple[str, ...]
    code: int
    names: tuple[str, ...] = ()
    files: tuple[tuple[str, bytes | None], ...] = ()
    lib: Callable[[Path], object] | None = field(default=None, compare=False)
    same_message: bool = True
    chmod: str | None = None
    absent: tuple[str, ...] = ()
    not_written: tuple[str, ...] = ()
    max_seconds: float | None = None

    def argv_in(self, d: Path) -> list[str]:
        return [a.replace("{dir}", str(d)) for a in self.argv]

    def names_in(self, d: Path) -> list[str]:
        return [n.replace("{dir}", str(d)) for n in self.names]


# ------------------------------------------------------------------------------------------
# Bases
# ------------------------------------------------------------------------------------------
@functools.cache
def rendered(model: str) -> str:
    """The URDF text of a bundled model with its default arguments (valid)."""
    from urdfscrew.formats.models import read_model_text, resolve_model

    return read_model_text(resolve_model(model))


def mutate(model: str, fn: Callable[[ET.Element], object]) -> bytes:
    """The rendered model with ``fn`` applied to its parsed root."""
    root = ET.fromstring(rendered(model))
    fn(root)
    return ET.tostring(root, encoding="unicode").encode()


def joints(model: str) -> list[tuple[str, str]]:
    """(name, type) of the tree joints of a rendered model, in file order."""
    return [(j.get("name"), j.get("type")) for j in ET.fromstring(rendered(model)).iter("joint")]


def links(model: str) -> list[str]:
    return [ln.get("name") for ln in ET.fromstring(rendered(model)).iter("link")]


def loop_joints(model: str) -> list[str]:
    return [j.get("name") for j in ET.fromstring(rendered(model)).iter("loop_joint")]


def find(root: ET.Element, tag: str, name: str) -> ET.Element:
    return next(e for e in root.iter(tag) if e.get("name") == name)


def children_of(model: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for j in ET.fromstring(rendered(model)).iter("joint"):
        out.setdefault(j.find("parent").get("link"), []).append(j.find("child").get("link"))
    return out


def _lib_load(rel: str, args: dict | None = None):
    """The library path of ``urdfscrew analyse FILE``: load, then analyse (assembles)."""

    def call(d: Path):
        import urdfscrew as us

        mech = us.load(f"{d}/{rel}" if rel else "", args)  # the very string of argv
        return us.analyse(mech, finite=False)

    return call


def _file_case(cid: str, cat: str, content: bytes, names: tuple[str, ...], code: int = 1,
               name: str = "model.urdf") -> Case:
    return Case(cid, cat, ("analyse", f"{{dir}}/{name}"), code,
                (f"{{dir}}/{name}", *names), ((name, content),), _lib_load(name))


# ------------------------------------------------------------------------------------------
# Generators of file faults (plain URDF)
# ------------------------------------------------------------------------------------------
def gen_empty() -> Iterator[Case]:
    for k, text in enumerate([b"", b"   \n", b"\n\n\t\n", b"\r\n"]):
        yield _file_case(f"empty/{k}", "empty", text, ("the file is empty", "expected URDF"))


def gen_binary() -> Iterator[Case]:
    rng = random.Random(1)
    yield _file_case("binary/all-bytes", "binary", bytes(range(256)), ("not a text file",))
    for k, n in enumerate([16, 300, 4096]):
        data = b"\xff" + bytes(rng.randrange(256) for _ in range(n))
        yield _file_case(f"binary/random-{k}", "binary", data, ("not a text file",))
    yield _file_case("binary/utf16", "binary", rendered("3rps").encode("utf-16"),
                     ("not a text file",))
    yield _file_case("binary/gzip", "binary", gzip.compress(rendered("3rps").encode(), mtime=0),
                     ("not a text file",))
    yield _file_case("binary/nul", "binary", b"\x00\x00<robot name='x'/>", ("malformed XML",))
    yield _file_case("binary/latin1", "binary", "<robot name='caf\xe9'/>".encode("latin-1"),
                     ("not a text file",))


def gen_truncated() -> Iterator[Case]:
    text = rendered("3rps").encode()
    end = text.rindex(b"</robot>")  # any cut before the closing tag leaves malformed XML
    rng = random.Random(2)
    offsets = sorted({1, 2, 10, end - 1, end, *range(50, end, end // 30),
                      *(rng.randrange(1, end) for _ in range(10))})
    for off in offsets:
        yield _file_case(f"truncated/at-{off}", "truncated", text[:off], ("malformed XML",))


def gen_wrong_root() -> Iterator[Case]:
    body = rendered("3rps")
    for tag in ["sdf", "urdf", "Robot", "html", "model"]:
        text = re.sub(r"<robot\b", f"<{tag}", body, count=1).replace("</robot>", f"</{tag}>")
        names = ((f"the root element is <{tag}>", "expected <robot>") if tag != "sdf" else
                 ("expected one <model> under <sdf>, found 0",))  # SDF's reader takes <sdf>
        yield _file_case(f"root/{tag}", "root", text.encode(), names)
    text = body.replace('<robot name="3rps"', '<robot xmlns="http://example.com/ns" name="3rps"')
    yield _file_case("root/namespaced", "root", text.encode(), ("expected <robot>",))


def gen_duplicates() -> Iterator[Case]:
    for ln in links("3rps"):
        content = mutate("3rps", lambda r, ln=ln: r.append(ET.fromstring(
            ET.tostring(find(r, "link", ln)))))
        yield _file_case(f"duplicate/link-{ln}", "duplicate", content,
                         (f"duplicate link name '{ln}'",))
    for jn, _ in joints("3rps"):
        content = mutate("3rps", lambda r, jn=jn: r.append(ET.fromstring(
            ET.tostring(find(r, "joint", jn)))))
        yield _file_case(f"duplicate/joint-{jn}", "duplicate", content,
                         (f"duplicate joint name '{jn}'",))
    for lj in loop_joints("3rps"):
        content = mutate("3rps", lambda r, lj=lj: find(r, "loop_joint", lj).set("name", "P1"))
        yield _file_case(f"duplicate/loop-joint-{lj}", "duplicate", content,
                         ("loop_joint name 'P1' is already used",))


def gen_missing_links() -> Iterator[Case]:
    for jn, _ in joints("3rps"):
        for role in ("parent", "child"):
            content = mutate("3rps", lambda r, jn=jn, role=role: find(r, "joint", jn).find(
                role).set("link", "ghost_link"))
            yield _file_case(f"missing-link/{jn}-{role}", "missing-link", content,
                             (f"joint '{jn}': {role} link 'ghost_link' does not exist",))
    for jn, _ in joints("3rps")[:3]:
        content = mutate("3rps", lambda r, jn=jn: find(r, "joint", jn).remove(
            find(r, "joint", jn).find("parent")))
        yield _file_case(f"missing-link/{jn}-no-parent-element", "missing-link", content,
                         (f"joint '{jn}' needs <parent link=...> and <child link=...>",))
        content = mutate("3rps", lambda r, jn=jn: find(r, "joint", jn).find("child").attrib.pop(
            "link"))
        yield _file_case(f"missing-link/{jn}-child-without-link", "missing-link", content,
                         (f"joint '{jn}' needs <parent link=...> and <child link=...>",))


def gen_two_parents() -> Iterator[Case]:
    js = [jn for jn, _ in joints("3rps")]
    for k, jn in enumerate(js):
        other = js[(k + 1) % len(js)]

        def fn(r, jn=jn, other=other):
            find(r, "joint", jn).find("child").set(
                "link", find(r, "joint", other).find("child").get("link"))

        root = ET.fromstring(mutate("3rps", fn))
        child = find(root, "joint", jn).find("child").get("link")
        yield _file_case(f"two-parents/{jn}", "two-parents", mutate("3rps", fn),
                         (f"link '{child}' has two parents", jn, other, "<loop_joint>"))


def gen_cycles() -> Iterator[Case]:
    kids = children_of("3rps")
    for jn, _ in joints("3rps"):
        root = ET.fromstring(rendered("3rps"))
        child = find(root, "joint", jn).find("child").get("link")
        grand = kids.get(child, [])
        if not grand:
            continue
        content = mutate("3rps", lambda r, jn=jn, g=grand[0]: find(r, "joint", jn).find(
            "parent").set("link", g))
        yield _file_case(f"cycle/{jn}-under-{grand[0]}", "cycle", content,
                         ("the joints form a cycle through link", jn, "<loop_joint>"))
    for jn, _ in joints("3rps")[:2]:
        content = mutate("3rps", lambda r, jn=jn: find(r, "joint", jn).find("parent").set(
            "link", find(r, "joint", jn).find("child").get("link")))
        yield _file_case(f"cycle/{jn}-self", "cycle", content,
                         ("the joints form a cycle through link", jn))


BAD_NUMBERS = {  # kind -> (value, expected phrase)
    "text": ("a b c", "is not 3 numbers"),
    "nan": ("0 nan 0", "must be finite (no NaN or inf)"),
    "inf": ("-inf 0 0", "must be finite (no NaN or inf)"),
    "huge": ("0 0 1e300", "is out of range (|value| <= 1e+09)"),
}
ODD_NUMBERS = {  # accepted by Python's float(), refused by urdfdom: refused everywhere
    "underscore": ("1_0 0 0", "is not 3 numbers"),
    "unicode-digit": ("\uff11 0 0", "is not 3 numbers"),
    "hex": ("0x1 0 0", "is not 3 numbers"),
    "count": ("0 0", "must have 3 numbers, has 2"),
    "comma": ("0,0,0", "is not 3 numbers"),
}


def gen_numbers() -> Iterator[Case]:
    """Every joint in turn: non-numeric, NaN, inf and huge values in xyz, rpy and axis."""
    for k, (jn, jt) in enumerate(joints("3rps")):
        slots = [("origin", "xyz", "origin xyz"), ("origin", "rpy", "origin rpy")]
        if jt != "fixed":
            slots.append(("axis", "xyz", "axis"))
        kinds = dict(BAD_NUMBERS)
        odd = list(ODD_NUMBERS.items())[k % len(ODD_NUMBERS)]  # one odd spelling per joint
        kinds[odd[0]] = odd[1]
        for tag, attr, what in slots:
            for kind, (value, phrase) in kinds.items():
                content = mutate("3rps", lambda r, jn=jn, tag=tag, attr=attr, v=value: find(
                    r, "joint", jn).find(tag).set(attr, v))
                yield _file_case(f"numbers/{jn}-{tag}-{attr}-{kind}", "numbers", content,
                                 (f"joint '{jn}' {what}='{value}'", phrase))
    for lj in loop_joints("3rps"):
        for tag in ("link1", "link2"):
            for attr in ("xyz", "rpy"):
                for kind, (value, phrase) in BAD_NUMBERS.items():
                    content = mutate("3rps", lambda r, lj=lj, tag=tag, attr=attr, v=value: find(
                        r, "loop_joint", lj).find(tag).set(attr, v))
                    yield _file_case(f"numbers/{lj}-{tag}-{attr}-{kind}", "numbers", content,
                                     (f"loop_joint '{lj}' {tag} {attr}='{value}'", phrase))


def gen_axes() -> Iterator[Case]:
    movable = [jn for jn, jt in joints("3rps") if jt != "fixed"]
    for jn in movable:
        content = mutate("3rps", lambda r, jn=jn: find(r, "joint", jn).find("axis").set(
            "xyz", "0 0 0"))
        yield _file_case(f"zero-axis/{jn}", "zero-axis", content,
                         (f"joint '{jn}' axis='0 0 0' is a zero vector", "non-zero direction"))
        # <axis/> without xyz: urdfdom gives Pinocchio a zero axis (a silent wrong answer
        # before the check in description.py).
        content = mutate("3rps", lambda r, jn=jn: find(r, "joint", jn).find("axis").attrib.pop(
            "xyz"))
        yield _file_case(f"axis-without-xyz/{jn}", "axis-without-xyz", content,
                         (f"joint '{jn}': <axis> has no xyz attribute", "<axis xyz="))
    content = mutate("3rps", lambda r: find(r, "joint", "R1").find("axis").set("xyz",
                                                                                "1e-13 0 0"))
    yield _file_case("zero-axis/R1-tiny", "zero-axis", content, ("joint 'R1' axis", "zero"))
    for lj in loop_joints("3upu"):
        for tag in ("axis", "axis2"):
            content = mutate("3upu", lambda r, lj=lj, tag=tag: find(r, "loop_joint", lj).find(
                tag).set("xyz", "0 0 0"))
            yield _file_case(f"zero-axis/{lj}-{tag}", "zero-axis", content,
                             (f"loop_joint '{lj}' {tag}='0 0 0' is a zero vector",))


BAD_TYPES = ["ball", "floating", "planar", "", None, "Revolute", "screw"]


def _type_phrase(t: str | None) -> str:
    if t is None:
        return "has no type attribute; expected one of revolute, continuous, prismatic, fixed"
    if t == "floating":
        return "floating joints are not supported"
    if t == "planar":
        return "URDF planar joints are not supported"
    return f"has type '{t}'; expected one of revolute, continuous, prismatic, fixed"


def gen_types() -> Iterator[Case]:
    def set_type(r, jn, t):
        el = find(r, "joint", jn)
        if t is None:
            el.attrib.pop("type")
        else:
            el.set("type", t)

    pairs = [(jn, BAD_TYPES[k % len(BAD_TYPES)]) for k, (jn, _) in enumerate(joints("3rps"))]
    pairs += [("R2", t) for t in BAD_TYPES]
    for jn, t in dict.fromkeys(pairs):
        content = mutate("3rps", lambda r, jn=jn, t=t: set_type(r, jn, t))
        yield _file_case(f"joint-type/{jn}-{t!r}", "joint-type", content,
                         (f"joint '{jn}'", _type_phrase(t)))


AXIS_TYPES = ["revolute", "continuous", "prismatic", "cylindrical", "planar", "universal"]


def gen_loop_joints() -> Iterator[Case]:
    for lj in loop_joints("3rps"):
        for tag in ("link1", "link2"):
            content = mutate("3rps", lambda r, lj=lj, tag=tag: find(r, "loop_joint", lj).find(
                tag).set("link", "ghost_link"))
            yield _file_case(f"loop-joint/{lj}-{tag}-missing-link", "loop-joint", content,
                             (f"loop_joint '{lj}': {tag} link 'ghost_link' does not exist",))
            content = mutate("3rps", lambda r, lj=lj, tag=tag: find(r, "loop_joint", lj).remove(
                find(r, "loop_joint", lj).find(tag)))
            yield _file_case(f"loop-joint/{lj}-no-{tag}", "loop-joint", content,
                             (f"loop_joint '{lj}' needs <{tag} link=... xyz=... rpy=...>",))
        for t in ("ball", "gear", "Spherical"):
            content = mutate("3rps", lambda r, lj=lj, t=t: find(r, "loop_joint", lj).set(
                "type", t))
            yield _file_case(f"loop-joint/{lj}-type-{t}", "loop-joint", content,
                             (f"loop_joint '{lj}' has type '{t}'; expected one of", "spherical"))
        content = mutate("3rps", lambda r, lj=lj: find(r, "loop_joint", lj).attrib.pop("type"))
        yield _file_case(f"loop-joint/{lj}-no-type", "loop-joint", content,
                         (f"loop_joint '{lj}' has no type attribute; expected one of",))
        for t in AXIS_TYPES:  # a type that needs <axis>, without one
            content = mutate("3rps", lambda r, lj=lj, t=t: find(r, "loop_joint", lj).set(
                "type", t))
            yield _file_case(f"loop-joint/{lj}-{t}-without-axis", "loop-joint", content,
                             (f"loop_joint '{lj}' of type {t} needs <axis xyz=...>",))
        content = mutate("3rps", lambda r, lj=lj: find(r, "loop_joint", lj).find("link1").set(
            "link", "platform"))
        yield _file_case(f"loop-joint/{lj}-to-itself", "loop-joint", content,
                         (f"loop_joint '{lj}' joins link 'platform' to itself",))
    content = mutate("3rps", lambda r: find(r, "loop_joint", "S2").attrib.pop("name"))
    yield _file_case("loop-joint/no-name", "loop-joint", content,
                     ("a <loop_joint> has no name attribute",))
    for lj in loop_joints("3upu"):
        content = mutate("3upu", lambda r, lj=lj: find(r, "loop_joint", lj).remove(
            find(r, "loop_joint", lj).find("axis2")))
        yield _file_case(f"loop-joint/{lj}-universal-without-axis2", "loop-joint", content,
                         (f"loop_joint '{lj}' of type universal needs <axis2 xyz=...>",))
        content = mutate("3upu", lambda r, lj=lj: find(r, "loop_joint", lj).find("axis").set(
            "xyz", "x 1 0"))
        yield _file_case(f"loop-joint/{lj}-axis-text", "loop-joint", content,
                         (f"loop_joint '{lj}' axis='x 1 0' is not 3 numbers",))


def gen_cannot_close() -> Iterator[Case]:
    """Loops that cannot close: a limb too short to reach its platform joint.

    (A universal loop joint whose axes are written parallel is not in the corpus: whether it
    closes depends on the configuration; test_bad_input.py checks what happens.)
    """
    for lj, xyz in [("R2_platform", "5 0 0"), ("R2_platform", "0 50 0"),
                    ("R3_platform", "1000 0 0"), ("R3_platform", "0 0 3")]:
        content = mutate("3rrr", lambda r, lj=lj, xyz=xyz: find(r, "loop_joint", lj).find(
            "link2").set("xyz", xyz))
        yield _file_case(f"cannot-close/3rrr-{lj}-{xyz.replace(' ', '_')}", "cannot-close",
                         content, (f"cannot close loop '{lj}'", "residual", "unreachable"))


def gen_mechanism() -> Iterator[Case]:
    def set_attr(attr, value):
        return lambda r: r.find("mechanism").set(attr, value)

    all_links = links("3rps")
    cases = [
        ("base-missing", set_attr("base", "ghost_base"),
         ("<mechanism> base link 'ghost_base' does not exist; links are: base",)),
        ("platform-missing", set_attr("platform", "ghost_plate"),
         ("<mechanism> platform link 'ghost_plate' does not exist; links are: base",)),
        ("platform-is-base", set_attr("platform", "base"),
         ("the platform 'base' cannot be the base",)),
        ("two-mechanisms", lambda r: r.append(ET.Element("mechanism", base="base")),
         ("more than one <mechanism> element",)),
    ]
    for ln in all_links[2:5]:
        cases.append((f"base-{ln}-not-root", set_attr("base", ln),
                      (f"<mechanism> base '{ln}' moves relative to the URDF root 'base'",
                       "the base must be the root or a link fixed to it (base)")))

    def fixed_plate(r):
        r.append(ET.Element("link", name="plate"))
        j = ET.SubElement(r, "joint", name="plate_mount", type="fixed")
        ET.SubElement(j, "parent", link="base")
        ET.SubElement(j, "child", link="plate")
        r.find("mechanism").set("platform", "plate")

    cases.append(("platform-fixed-to-base", fixed_plate,
                  ("the platform 'plate' is rigidly fixed to the base",)))
    for cid, fn, names in cases:
        yield _file_case(f"mechanism/{cid}", "mechanism", mutate("3rps", fn), names)


def gen_actuators() -> Iterator[Case]:
    def set_acts(names):
        def fn(r):
            for a in r.findall("actuator"):
                r.remove(a)
            for n in names:
                el = ET.SubElement(r, "actuator")
                if n is not None:
                    el.set("joint", n)
        return fn

    movable = "R1, P1, S1_x, S1_y, S1_z, R2, P2, R3, P3"
    for bad in ["P9", "ghost_joint", "S2", "platform_mount", "p1"]:
        yield _file_case(f"actuator/{bad}", "actuator", mutate("3rps", set_acts(["P1", bad])),
                         (f"<actuator joint='{bad}'>: expected a movable, non-mimic tree joint",
                          movable))
    yield _file_case("actuator/no-joint-attribute", "actuator",
                     mutate("3rps", set_acts([None])),
                     ("an <actuator> has no joint attribute",))
    yield _file_case("actuator/listed-twice", "actuator",
                     mutate("3rps", set_acts(["P1", "P2", "P1"])),
                     ("<actuator joint='P1'> is listed twice",))

    def mimic_act(r):
        ET.SubElement(find(r, "joint", "R2"), "mimic", joint="R1")
        set_acts(["R2"])(r)

    yield _file_case("actuator/mimic", "actuator", mutate("3rps", mimic_act),
                     ("<actuator joint='R2'>: expected a movable, non-mimic tree joint",))


def gen_mimic() -> Iterator[Case]:
    for k, (target, extra, phrase) in enumerate([
            ("ghost_joint", {}, "joint 'R2' mimics 'ghost_joint', which the file does not"),
            ("platform_mount", {}, "joint 'R2' mimics 'platform_mount', which is not a movable"),
            ("R2", {}, "joint 'R2' mimics 'R2', which is not a movable"),
            ("R1", {"multiplier": "nan"}, "joint 'R2' mimic multiplier='nan' must be finite"),
            ("R1", {"offset": "one"}, "joint 'R2' mimic offset='one' is not 1 numbers"),
            ("R1", {"multiplier": "1e300"}, "joint 'R2' mimic multiplier='1e300' is out of")]):
        content = mutate("3rps", lambda r, t=target, e=extra: ET.SubElement(
            find(r, "joint", "R2"), "mimic", joint=t, **e))
        yield _file_case(f"mimic/{k}-{target}", "mimic", content, (phrase,))


def gen_structure() -> Iterator[Case]:
    yield _file_case("structure/no-links", "structure", b'<robot name="x"/>',
                     ("the robot has no <link>",))
    yield _file_case("structure/link-without-name", "structure",
                     mutate("3rps", lambda r: find(r, "link", "leg2_lower").attrib.pop("name")),
                     ("a <link> has no name attribute",))
    yield _file_case("structure/joint-without-name", "structure",
                     mutate("3rps", lambda r: find(r, "joint", "R2").attrib.pop("name")),
                     ("a <joint> has no name attribute",))
    yield _file_case("structure/one-link", "structure",
                     b'<robot name="x"><link name="a"/></robot>',
                     ("nothing to analyse: no movable joint and no platform",))
    yield _file_case("structure/island", "structure",
                     mutate("3rps", lambda r: r.append(ET.Element("link", name="island"))),
                     ("link 'island' is not connected to the tree rooted at 'base'",))


#: Our prefix for what urdfdom (inside Pinocchio) refuses; its own words follow.
URDFDOM = "Pinocchio cannot read the URDF: "


def gen_urdfdom() -> Iterator[Case]:
    """Faults only urdfdom (inside Pinocchio) sees; it reports them on fd 2, several lines.

    After our prefix the words are urdfdom's: only the joint or link name is looked for.
    """
    for jn, jt in joints("3rps"):
        if jt == "fixed":
            continue
        content = mutate("3rps", lambda r, jn=jn: find(r, "joint", jn).remove(
            find(r, "joint", jn).find("limit")))
        yield _file_case(f"urdfdom/{jn}-no-limit", "urdfdom", content,
                         (URDFDOM, jn))
    for jn, attr, value in [("R1", "lower", "nan"), ("P2", "upper", "abc"),
                            ("R3", "effort", "1e999")]:
        content = mutate("3rps", lambda r, jn=jn, a=attr, v=value: find(r, "joint", jn).find(
            "limit").set(a, v))
        yield _file_case(f"urdfdom/{jn}-limit-{attr}-{value}", "urdfdom", content,
                         (URDFDOM, jn))
    for ln, path, attr, value in [("leg2_lower", "inertial/mass", "value", "abc"),
                                  ("leg3_upper", "inertial/inertia", "ixx", "nan"),
                                  ("platform", "inertial/origin", "xyz", "0 x 0")]:
        content = mutate("3rps", lambda r, ln=ln, p=path, a=attr, v=value: find(
            r, "link", ln).find(p).set(a, v))
        yield _file_case(f"urdfdom/{ln}-{attr}-{value}", "urdfdom", content,
                         (URDFDOM, ln))
    yield _file_case("urdfdom/robot-without-name", "urdfdom",
                     mutate("3rps", lambda r: r.attrib.pop("name")),
                     (URDFDOM,))


def gen_limits() -> Iterator[Case]:
    """Every movable joint in turn with ``<limit>`` bounds the wrong way round (issue 22: they
    were analysed without a word), and an upper bound below URDF's default lower bound, 0."""
    for jn, jt in joints("3rps"):
        if jt == "fixed":
            continue
        lo, hi = ("0.1", "-0.1") if jt == "prismatic" else ("3", "-3")

        def swap(r, jn=jn, lo=lo, hi=hi):
            lim = find(r, "joint", jn).find("limit")
            lim.set("lower", lo)
            lim.set("upper", hi)

        yield _file_case(f"limit/{jn}-lower-above-upper", "limit", mutate("3rps", swap),
                         (f"joint '{jn}': <limit> lower {lo} > upper {hi}",
                          "expected lower <= upper"))

    def below_default(r):
        lim = find(r, "joint", "R2").find("limit")
        lim.attrib.pop("lower")
        lim.set("upper", "-0.5")

    yield _file_case("limit/R2-upper-below-default-lower", "limit", mutate("3rps", below_default),
                     ("joint 'R2': <limit> lower 0 > upper -0.5",))


# ------------------------------------------------------------------------------------------
# xacro faults (a copy of the bundled models folder in the case folder)
# ------------------------------------------------------------------------------------------
#: In a xacro case's names: our prefix for xacro's failures, ``FILE: xacro error: ``.
XACRO_ERROR = "<xacro error>"


def _xacro_source(model: str) -> str:
    return (MODELS / model / f"{model}.urdf.xacro").read_text(encoding="utf-8")


def _xacro_case(cid: str, model: str, text: str, names: tuple[str, ...], code: int = 1,
                args: dict[str, str] | None = None) -> Case:
    rel = f"models/{model}/{model}.urdf.xacro"
    argv = ["analyse", f"{{dir}}/{rel}"]
    for k, v in (args or {}).items():
        argv += ["--arg", f"{k}:={v}"]
    names = tuple(f"{{dir}}/{rel}: xacro error: " if n == XACRO_ERROR else n for n in names)
    return Case(cid, cid.split("/")[0], tuple(argv), code, (f"{{dir}}/{rel}", *names),
                (("models", b"<copy models>"), (rel, text.encode())), _lib_load(rel, args))


def _model_names() -> list[str]:
    return sorted(d.name for d in MODELS.iterdir() if (d / f"{d.name}.urdf.xacro").is_file())


def _inject(text: str, snippet: str) -> str:
    i = text.rindex("</robot>")
    return text[:i] + snippet + "\n" + text[i:]


def gen_xacro() -> Iterator[Case]:
    src = _xacro_source("3rps")
    end = src.rindex("</robot>")
    rng = random.Random(3)
    for off in sorted({1, 30, end - 1, *(rng.randrange(40, end) for _ in range(12))}):
        yield _xacro_case(f"xacro-syntax/at-{off}", "3rps", src[:off], (XACRO_ERROR,))
    for model in _model_names():
        text = _xacro_source(model)
        for arg in re.findall(r'<xacro:arg\s+name="([^"]+)"', text):
            if f"$(arg {arg})" not in text:
                continue
            cut = re.sub(rf'<xacro:arg\s+name="{re.escape(arg)}"[^>]*/>', "", text)
            yield _xacro_case(f"xacro-missing-arg/{model}-{arg}", model, cut,
                              (f"undefined xacro argument '{arg}': pass it as {arg}:=VALUE",))
        # After our "FILE: xacro error: " the text is xacro's (expat's, Python's): only the
        # name the file wrote is looked for in it.
        yield _xacro_case(f"xacro-undefined/{model}-property", model,
                          _inject(text, '<link name="${no_such_property}"/>'),
                          (XACRO_ERROR, "no_such_property"))
        yield _xacro_case(f"xacro-undefined/{model}-macro", model,
                          _inject(text, "<xacro:no_such_macro/>"),
                          (XACRO_ERROR, "no_such_macro"))
        yield _xacro_case(f"xacro-syntax/{model}-unclosed", model,
                          _inject(text, '<link name="open">'), (XACRO_ERROR,))
        yield _xacro_case(f"xacro-syntax/{model}-expression", model,
                          _inject(text, '<link name="${1 +}"/>'), (XACRO_ERROR,))
        yield _xacro_case(f"xacro-find/{model}-unknown-package", model,
                          _inject(text, '<link name="$(find no_such_pkg)"/>'),
                          ("$(find no_such_pkg): unknown package 'no_such_pkg'",
                           "urdfscrew resolves only", "urdfscrew_models"))
        args = re.findall(r'<xacro:arg\s+name="([^"]+)"', text)
        yield _xacro_case(f"xacro-arg/{model}-unknown-name", model, text,
                          ("unknown xacro argument 'no_such_arg'; the model declares: "
                           + ", ".join(sorted(args)),), code=2, args={"no_such_arg": "1"})
    yield _xacro_case("xacro-find/env-unset", "3rps",
                      _inject(src, '<link name="$(env URDFSCREW_SURELY_UNSET_VARIABLE)"/>'),
                      ("environment variable 'URDFSCREW_SURELY_UNSET_VARIABLE' is not set",))
    yield _xacro_case("xacro-find/include-missing", "3rps",
                      _inject(src, '<xacro:include filename="no_such_file.xacro"/>'),
                      (XACRO_ERROR, "no_such_file.xacro"))
    for arg, value, phrase in [("h", "abc", XACRO_ERROR), ("rb", "nan", "must be finite"),
                               ("rp", "", XACRO_ERROR), ("h", "1e400", "must be finite")]:
        yield _xacro_case(f"xacro-arg/3rps-{arg}-{value or 'empty'}", "3rps", src, (phrase,),
                          args={arg: value})


# ------------------------------------------------------------------------------------------
# Hostile inputs (issue 22): escapes, bombs, code, control characters
# ------------------------------------------------------------------------------------------
XACRO_NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
#: The text of the files a hostile model reaches for outside its package (never echoed).
SECRET = "SECRET-TEXT-7c1f"
#: Seconds any hostile case may take (the slowest bomb ends in about 8 s on two cores).
HOSTILE_SECONDS = 30.0


def xacro_document(body: str) -> str:
    """A xacro file of one robot holding ``body``."""
    return f'<?xml version="1.0"?>\n<robot name="r" {XACRO_NS}>\n{body}\n</robot>\n'


def xacro_bombs() -> dict[str, tuple[str, str]]:
    """Small xacro bodies (under 8 KB) whose rendering would need more than any machine has,
    each with the limit it meets first (urdfscrew.formats.xacro_limits' words)."""
    nested = ['<xacro:macro name="m0"><link name="l"/></xacro:macro>'] + [
        f'<xacro:macro name="m{k}"><xacro:m{k - 1}/><xacro:m{k - 1}/></xacro:macro>'
        for k in range(1, 41)]  # 2^40 links
    blocks = ['<xacro:macro name="b0" params="*x"><g><xacro:insert_block name="x"/>'
              '</g></xacro:macro>'] + [  # each level inserts its block twice: 2^40 elements
        f'<xacro:macro name="b{k}" params="*x"><xacro:b{k - 1}><g><xacro:insert_block'
        f' name="x"/><xacro:insert_block name="x"/></g></xacro:b{k - 1}></xacro:macro>'
        for k in range(1, 41)]
    doubling = ['<xacro:property name="p0" value="aaaaaaaaaaaaaaaa"/>'] + [
        f'<xacro:property name="p{k}" value="${{p{k - 1} + p{k - 1}}}"/>' for k in range(1, 41)]
    powers = ['<xacro:property name="q0" value="${10**60}"/>'] + [
        f'<xacro:property name="q{k}" value="${{q{k - 1}**60}}"/>' for k in range(1, 8)]
    value = "would make a value of more than"
    return {
        "macro-2^40": ("".join(nested) + "<xacro:m40/>", "calls macros more than"),
        "block-2^40": ("".join(blocks) + '<xacro:b40><link name="l"/></xacro:b40>',
                       "expands more than"),
        "wide-macros": ('<xacro:macro name="m1">' + '<link name="a"/>' * 100
                        + '</xacro:macro><xacro:macro name="m2">' + "<xacro:m1/>" * 100
                        + "</xacro:macro>" + "<xacro:m2/>" * 10, "expands more than"),
        "string-repetition": ("""<link name="${'a' * 10**9}"/>""", value),
        "list-repetition": ('<link name="${len([0] * 10**8)}"/>', value),
        "string-doubling": ("".join(doubling) + '<link name="${p40}"/>', value),
        "power-chain": ("".join(powers) + '<link name="${q7}"/>', value),
        "format-width": ("""<link name="${'%0999999999d' % 1}"/>""", value),
        "display-then-str": ('<xacro:property name="s" value="${\'a\' * 10**6}"/>'
                             '<xacro:property name="t" value="${[s, s, s, s, s, s, s, s]}"/>'
                             '<link name="${str([t, t, t, t, t, t, t, t])}"/>', value),
        "eval-repetition": ("""<link name="$(eval 'a' * 10**9)"/>""", value),
        "recursive-macro": ('<xacro:macro name="r" params="n"><xacro:r n="${n+1}"/>'
                            '</xacro:macro><xacro:r n="0"/>', "macro calls nest more than"),
        "self-include": ('<xacro:include filename="m.urdf.xacro"/>', "includes nest more than"),
    }


def yaml_laughs(levels: int = 9, width: int = 9) -> str:
    """A billion-laughs closure YAML: ``width ** levels`` names from under 1 KB of aliases."""
    lines = ["a0: &a0 [" + ", ".join(["lol"] * width) + "]"]
    lines += [f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * width) + "]"
              for k in range(1, levels)]
    return "\n".join(lines) + f"\nclosed_loop: *a{levels - 1}\ntype: *a{levels - 1}\n"


def _hostile(cid: str, argv: tuple[str, ...], names: tuple[str, ...],
             files: tuple[tuple[str, bytes | None], ...], lib: Callable | None = None,
             code: int = 1, **kw: object) -> Case:
    return Case(cid, cid.split("/")[0], argv, code, names, files, lib,
                max_seconds=HOSTILE_SECONDS, **kw)


def gen_hostile() -> Iterator[Case]:
    """What a hostile or careless file tries: read outside its package, expand past any
    machine, run code, break the one-line error."""
    model = "top/pkg/m.urdf.xacro"
    outside = (("outside/secret-part.xml",
                f'<robot {XACRO_NS}><link name="{SECRET}"/></robot>'.encode()),
               ("outside/secret.xml", f"{SECRET} is not XML\n".encode()))
    for key, spec in [("find-dotdot", "$(find pkg)/../../outside/secret-part.xml"),
                      ("find-parent-package", "$(find top)/../outside/secret.xml"),
                      ("relative-dotdot", "../../outside/secret-part.xml")]:
        text = xacro_document(f'<xacro:include filename="{spec}"/><link name="base"/>')
        target = spec.rsplit("/", 2)[-2:]
        yield _hostile(f"xacro-escape/{key}", ("analyse", f"{{dir}}/{model}"),
                       (f"{{dir}}/{model}", "outside the model's folder", "/".join(target)),
                       ((model, text.encode()), *outside), _lib_load(model), absent=(SECRET,))
    for key, (body, phrase) in xacro_bombs().items():
        rel = "pkg/m.urdf.xacro"
        yield _hostile(f"xacro-bomb/{key}", ("analyse", f"{{dir}}/{rel}"),
                       (f"{{dir}}/{rel}", phrase, "docs/formats.md"),
                       ((rel, xacro_document(body).encode()),), _lib_load(rel),
                       absent=("aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa",))
    payload = ("${list((g := (g.gi_frame.f_back.f_back.f_builtins['open'](xacro.abs_filename("
               "'marker'), 'w').write('x') for _ in [1])))}")
    code_model = xacro_document(
        f'<link name="base"/><link name="tip"/><joint name="J{payload}" type="revolute">'
        '<parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    for command in ("analyse", "convert"):
        argv = ("analyse", "{dir}/pkg/m.urdf.xacro") if command == "analyse" else (
            "convert", "{dir}/pkg/m.urdf.xacro", "{dir}/out.urdf")
        yield _hostile(f"xacro-code/generator-frame-{command}", argv,
                       ("{dir}/pkg/m.urdf.xacro", "is refused", "--trust-xacro"),
                       (("pkg/m.urdf.xacro", code_model.encode()),),
                       _lib_load("pkg/m.urdf.xacro") if command == "analyse" else None,
                       not_written=("pkg/marker", "out.urdf"))
    yield from _hostile_yaml()
    newline_name = ('<robot name="r"><link name="base"/><link name="x&#10;urdfscrew: error:'
                    ' fake&#10;y&#x202e;gnp&#x2028;&#x85;z"/></robot>')  # a fake second line
    yield _hostile("control-chars/link-name", ("analyse", "{dir}/model.urdf"),
                   ("{dir}/model.urdf", "x\\nurdfscrew: error: fake\\n"
                    "y\\u202egnp\\u2028\\x85z"), (("model.urdf", newline_name.encode()),),
                   _lib_load("model.urdf"), absent=("\u202e", "\u2028", "\x85"))


def _hostile_yaml() -> Iterator[Case]:
    import reader_fixtures as fx

    urdf = fx.epr_files(fx.five_bar())["robot.urdf"].encode()
    for key, text, given, phrase, absent in [
            ("laughs-beside", yaml_laughs(), False, "aliases expand to more than", "lol"),
            ("laughs-given", yaml_laughs(), True, "aliases expand to more than", "lol"),
            ("recursive-alias", "closed_loop: &a [[x, y], *a]\n", False, "refers to itself",
             "x, y"),
            ("deep-nesting", "closed_loop: " + "[" * 3000 + "]" * 3000 + "\n", False,
             "nested more than 32 deep", "[[["),
            ("too-large", "closed_loop: [[a, b]]\n#" + "x" * (2 * 2**20) + "\n", False,
             "larger than 1048576 bytes", "xxxx"),
            ("mapping-for-a-list", "closed_loop: [[closedloop1_A, closedloop1_B]]\n"
             "type: ['3d']\nname_mot: {secret_key: secret_value}\n", False,
             "'name_mot' must be a list of names, got a mapping", "secret")]:
        argv = ("analyse", "{dir}/robot.urdf") + (("--loops", "{dir}/robot.yaml") if given
                                                  else ())
        yield _hostile(f"yaml-bomb/{key}", argv, ("{dir}/robot.yaml", phrase),
                       (("robot.urdf", urdf), ("robot.yaml", text.encode())),
                       _lib_load_loops("robot.urdf", "robot.yaml" if given else None),
                       absent=(absent,))
    yield _hostile("yaml-bomb/loops-dev-zero",
                   ("analyse", "{dir}/robot.urdf", "--loops", "/dev/zero"),
                   ("/dev/zero: not a regular file",), (("robot.urdf", urdf),),
                   lambda d: __import__("urdfscrew").load(f"{d}/robot.urdf", loops="/dev/zero"))


# ------------------------------------------------------------------------------------------
# Crashes, hangs and tracebacks (issue 22 §3): trees past Pinocchio's reach, devices, a map
# larger than memory, outputs that cannot be written
# ------------------------------------------------------------------------------------------
#: Seconds a case of gen_crashes may take in the driver (each ends in under 5 s here).
CRASH_SECONDS = 30.0


def big_tree(n: int, jtype: str = "fixed", star: bool = False) -> bytes:
    """Links l0..ln joined as a chain (l(i-1) -> li) or a star (l0 -> li) of ``jtype`` joints."""
    lim = '<limit lower="-1" upper="1" effort="1" velocity="1"/>' if jtype != "fixed" else ""
    parts = ['<robot name="big"><link name="l0"/>']
    for i in range(1, n + 1):
        parts.append(f'<link name="l{i}"/><joint name="j{i}" type="{jtype}"><parent link='
                     f'"l{0 if star else i - 1}"/><child link="l{i}"/><axis xyz="0 0 1"/>{lim}'
                     "</joint>")
    return ("\n".join(parts) + "</robot>").encode()


def _lib_call(fn: Callable[..., object]) -> Callable[[Path], object]:
    def call(d: Path):
        import urdfscrew as us

        return fn(us, str(d))

    return call


def gen_crashes() -> Iterator[Case]:
    S = "sweep"
    for cid, content, names in [
            ("chain-5000", big_tree(5000), ("5,000 joints deep", "at most 1,000")),
            ("star-60000", big_tree(60_000, star=True), ("60,001 links", "at most 10,000")),
            ("movable-500", big_tree(500, "revolute", star=True),
             ("500 movable joints", "at most 200"))]:
        case = _file_case(f"tree-size/{cid}", "tree-size", content, names)
        yield Case(case.id, case.category, case.argv, case.code, case.names, case.files,
                   case.lib, max_seconds=CRASH_SECONDS)
    yield Case("input-file/model-device", "input-file", ("analyse", "/dev/zero"), 1,
               ("/dev/zero", "is a device, not a regular file", "expected a .urdf"), (),
               _lib_call(lambda us, d: us.load("/dev/zero")), max_seconds=CRASH_SECONDS)
    yield Case("input-file/trajectory-device", "input-file",
               (S, "3rps", "--trajectory", "/dev/zero", "--quiet"), 2,
               ("/dev/zero", "the trajectory is a device, not a regular file",
                "expected a CSV file"),
               max_seconds=CRASH_SECONDS)
    big = ("--axis", "x=-0.1:0.1:1000", "--axis", "y=-0.1:0.1:1000", "--axis", "yaw=0:0.6:1000")
    for cid, out in [("in-memory", ()), ("npz", ("--out", "{dir}/m.npz"))]:
        yield Case(f"map-memory/{cid}", "map-memory",
                   ("map", "3rpr", "--arg", "actuation:=P", "--over", "pose", *big, "--quiet",
                    *out), 2, ("the map would hold about 177 GB in memory", "--out MAP.zarr"),
                   lib=_lib_call(lambda us, d, out=out: us.workspace_map(
                       us.load("3rpr", {"actuation": "P"}), [a for a in big if "=" in a],
                       over="pose", out=out[1].replace("{dir}", d) if out else None)),
                   max_seconds=CRASH_SECONDS)
    actuator_map = ("map", "3rps", "--over", "actuators", "--axis", "P1=-0.1:0:2", "--quiet")
    path = (*SWEEP_OK[:14], "--steps", "1", "--quiet")
    for cid, argv, names, files, lib in [
            ("sweep-csv-full", (S, "3rps", *path, "--csv", "/dev/full"),
             ("/dev/full: cannot write the CSV",), (),
             _lib_call(lambda us, d: us.sweep(us.load("3rps"), us.linear_path(
                 "pose", [0, 0, .35, 0, 0, 0], [0, 0, .36, 0, 0, 0], 1), csv_path="/dev/full"))),
            ("sweep-csv-folder", (S, "3rps", *path, "--csv", "{dir}/out"),
             ("{dir}/out: cannot write the CSV: it is a folder",), (("out", None),), None),
            ("sweep-plot-through-a-file", (S, "3rps", *path, "--plot", "{dir}/afile/p.png"),
             ("{dir}/afile/p.png: cannot write the figure", "'{dir}/afile' is not a folder"),
             (("afile", b"x"),), None),
            ("map-out-folder", (*actuator_map, "--out", "{dir}/m.npz"),
             ("{dir}/m.npz: cannot write the map: it is a folder",), (("m.npz", None),), None),
            ("map-npz-truncated", (*actuator_map, "--out", "{dir}/m.npz"),
             ("{dir}/m.npz exists and is not a map",), (("m.npz", b"PK\x03\x04\x14\x00"),),
             _lib_call(lambda us, d: us.workspace_map(us.load("3rps"), ["P1=-0.1:0:2"],
                                                      over="actuators", out=f"{d}/m.npz"))),
            ("map-html-in-missing-folder", (*actuator_map, "--html", "{dir}/no/v.html"),
             ("{dir}/no/v.html: cannot write the view", "does not exist"), (), None),
            ("draw-out-folder", ("draw", "3rps", "--plot", "{dir}/f.png"),
             ("{dir}/f.png: cannot write the figure: it is a folder",), (("f.png", None),),
             None),
            ("convert-out-folder", ("convert", "3rps", "{dir}/c.urdf"),
             ("{dir}/c.urdf: cannot write the file: it is a folder",), (("c.urdf", None),),
             None)]:
        yield Case(f"output/{cid}", "output", argv, 2, names, files, lib,
                   max_seconds=CRASH_SECONDS)


# ------------------------------------------------------------------------------------------
# Paths
# ------------------------------------------------------------------------------------------
def gen_paths() -> Iterator[Case]:
    ok = rendered("3rps").encode()
    yield Case("path/missing-file", "path", ("analyse", "{dir}/nothere.urdf"), 1,
               ("{dir}/nothere.urdf", "no such file", "model name"), (),
               _lib_load("nothere.urdf"))
    yield Case("path/missing-xacro", "path", ("analyse", "{dir}/nothere.urdf.xacro"), 1,
               ("{dir}/nothere.urdf.xacro", "no such file"), (),
               _lib_load("nothere.urdf.xacro"))
    yield Case("path/directory", "path", ("analyse", "{dir}/adir.urdf"), 1,
               ("{dir}/adir.urdf",
                "is a directory; expected a .urdf, .urdf.xacro, SDF .sdf or MJCF .xml file"),
               (("adir.urdf", None),), _lib_load("adir.urdf"))
    yield Case("path/directory-no-suffix", "path", ("analyse", "{dir}/adir/"), 1,
               ("{dir}/adir", "is a directory"), (("adir", None),), _lib_load("adir/"))
    # Tests run as root, where chmod 000 does not block reads: a path through a file instead.
    yield Case("path/inside-a-file", "path", ("analyse", "{dir}/afile.urdf/model.urdf"), 1,
               ("{dir}/afile.urdf/model.urdf", "'{dir}/afile.urdf' is not a directory"),
               (("afile.urdf", ok),), _lib_load("afile.urdf/model.urdf"))
    if os.geteuid() != 0:
        yield Case("path/unreadable", "path", ("analyse", "{dir}/secret.urdf"), 1,
                   ("{dir}/secret.urdf", "cannot read the file"),  # then the OS's words
                   (("secret.urdf", ok),), _lib_load("secret.urdf"), chmod="secret.urdf")
    yield Case("path/empty-name", "path", ("analyse", ""), 1,
               ("empty model name", "bundled model"), (), _lib_load(""))

    def unknown(d):
        import urdfscrew as us

        return us.load("no_such_model_xyz")

    yield Case("path/unknown-model", "path", ("analyse", "no_such_model_xyz"), 1,
               ("no_such_model_xyz: unknown model", "3rps"), (), unknown)

    def plain_with_args(d):
        import urdfscrew as us

        return us.load(str(d / "model.urdf"), {"h": "0.4"})

    yield Case("path/arg-on-plain-urdf", "path", ("analyse", "{dir}/model.urdf", "--arg",
                                                  "h:=0.4"), 2,
               ("{dir}/model.urdf", "--arg", "xacro arguments apply to .urdf.xacro models"),
               (("model.urdf", ok),), plain_with_args)

    def package_dir_missing(d):
        import urdfscrew as us

        return us.load("3rps", packages={"mypkg": str(d / "no_such_folder")})

    # --package NAME=DIR (issue 25 §5): no '=' is refused by the option's parser (the CLI
    # only); a folder that does not exist by the library too
    yield Case("path/package-without-equals", "path", ("analyse", "3rps", "--package",
                                                       "mypkg"), 2,
               ("--package 'mypkg'", "NAME=DIR"))
    yield Case("path/package-folder-missing", "path",
               ("analyse", "3rps", "--package", "mypkg={dir}/no_such_folder"), 2,
               ("package 'mypkg'", "{dir}/no_such_folder", "does not exist", "NAME=DIR"), (),
               package_dir_missing)


# ------------------------------------------------------------------------------------------
# Command-line flags on a valid model
# ------------------------------------------------------------------------------------------
def _mech_call(fn: Callable) -> Callable[[Path], object]:
    def call(d: Path):
        import urdfscrew as us

        return fn(us, us.load("3rps"))

    return call


def gen_flags() -> Iterator[Case]:
    nq = 9
    A = "analyse"

    def flag(cid, argv, code, names, lib=None, same=True):
        return Case(f"flags/{cid}", "flags", tuple(argv), code, tuple(names), (), lib, same)

    # wrong types (argparse). What argparse and the OS say is theirs (a Python release may
    # reword it): these cases look for our prefix, exit 2, one line and the option at fault.
    for opt, vals in [("--q", ["abc"]), ("--pose", ["0", "0", "x", "0", "0", "0"]),
                      ("--actuator-values", ["0.1", "one", "0.1"]), ("--tol", ["abc"])]:
        yield flag(f"type{opt}", [A, "3rps", opt, *vals], 2, [opt])
    for tol in ["0", "1", "-0.5", "nan", "inf"]:
        yield flag(f"tol-{tol}", [A, "3rps", "--tol", tol], 2,
                   ["--tol", "must be a number in (0, 1)"],
                   _mech_call(lambda us, m, t=tol: us.analyse(m, tol=float(t))), same=False)
    # configuration of the wrong length
    for n in [1, nq - 1, nq + 1, 3 * nq]:
        yield flag(f"q-length-{n}", [A, "3rps", "--q", *["0"] * n, *NO_FIN], 2,
                   [f"q has {n} values; this model needs {nq}", "joints: R1, P1"],
                   _mech_call(lambda us, m, n=n: m.assemble(q=[0.0] * n)))
    # non-finite and huge values, at every position
    for i in range(nq):
        bad = ["nan", "inf", "NaN"][i % 3]
        q = ["0"] * nq
        q[i] = bad
        yield flag(f"q-{bad}-at-{i}", [A, "3rps", "--q", *q, *NO_FIN], 2,
                   ["q must be finite (no NaN or inf)"],
                   _mech_call(lambda us, m, q=q: m.assemble(q=[float(v) for v in q])))
    # "-1e-9" is read as a (negative) number, outside (0, 1); "-inf" is no number, so
    # argparse takes it for an option: still one usage line.
    yield flag("tol-negative-exponent", [A, "3rps", "--tol", "-1e-9"], 2,
               ["--tol", "must be a number in (0, 1)"])
    yield flag("q-minus-inf", [A, "3rps", "--q", *["0"] * (nq - 1), "-inf"], 2,
               ["-inf"])
    yield flag("q-huge", [A, "3rps", "--q", *["1e300"] * nq, *NO_FIN], 2,
               ["q values must lie within"],
               _mech_call(lambda us, m: m.assemble(q=[1e300] * 9)))
    pose = ["0", "0", "0.35", "0", "0", "0"]
    for i in range(6):
        for kind, value, phrase in [("nan", "nan", "pose must be finite (no NaN or inf)"),
                                    ("huge", "1e20", "pose values must lie within")]:
            p = [value if k == i else v for k, v in enumerate(pose)]
            yield flag(f"pose-{kind}-at-{i}", [A, "3rps", "--pose", *p, *NO_FIN], 2, [phrase],
                       _mech_call(lambda us, m, p=p: m.assemble(pose=[float(v) for v in p])))
    for n in [1, 3, 5]:
        yield flag(f"pose-{n}-numbers", [A, "3rps", "--pose", *pose[:n]], 2,
                   ["--pose"])
    yield flag("pose-7-numbers", [A, "3rps", "--pose", *pose, "0"], 2,
               [])  # one usage line, exit 2
    for n in [1, 2, 4]:
        yield flag(f"actuator-values-{n}", [A, "3rps", "--actuator-values", *["0.1"] * n], 2,
                   [f"--actuator-values has {n} values for 3 actuators (P1, P2, P3)"],
                   _mech_call(lambda us, m, n=n: m.assemble(actuators=[0.1] * n)), same=False)
    for v in ["nan", "1e300"]:
        yield flag(f"actuator-values-{v}", [A, "3rps", "--actuator-values", v, "0", "0"], 2,
                   ["actuator value for 'P1' must"],
                   _mech_call(lambda us, m, v=v: m.assemble(actuators=[float(v), 0, 0])))
    # a platform load (analyse --load, issue 28): six finite numbers, a point only with a load
    load = ["0", "0", "-30", "0", "0", "0"]
    for i in range(6):
        w = ["nan" if k == i else v for k, v in enumerate(load)]
        yield flag(f"load-nan-at-{i}", [A, "3rps", "--load", *w, *NO_FIN], 2,
                   ["the load must be 6 finite numbers"])
    yield flag("load-point-inf", [A, "3rps", "--load", *load, "--load-point", "0", "inf", "0",
                                  *NO_FIN], 2, ["the load point must be 3 finite numbers"])
    yield flag("load-point-without-load", [A, "3rps", "--load-point", "0", "0", "0"], 2,
               ["--load-point", "--load"])
    # conflicting flags (one mutually exclusive group; --q is the guess of either)
    acts = ["--actuator-values", "0", "0", "0"]
    for cid, argv in [("pose-actuator-values", ["--pose", *pose, *acts])]:
        yield flag(f"conflict-{cid}", [A, "3rps", *argv], 2,
                   [a for a in argv if a.startswith("--")])  # both options named
    # unknown or malformed options
    for cid, argv, names in [
            ("unknown-flag", [A, "3rps", "--bogus"], ["--bogus"]),
            ("unknown-command", ["analyze-this", "3rps"], ["analyze-this"]),
            ("no-command", [], ["COMMAND"]),
            ("no-model", [A], ["model"]),
            ("arg-without-assign", [A, "3rps", "--arg", "h=0.4"],
             ["--arg 'h=0.4' must look like name:=value"]),
            ("arg-without-name", [A, "3rps", "--arg", ":=0.4"],
             ["--arg ':=0.4' must look like name:=value"]),
            ("empty-actuator-list", [A, "3rps", "--actuators", ","],
             ["--actuators must name joints, separated by spaces"])]:
        yield flag(cid, argv, 2, names)
    for acts, phrase in [("Q1,Q2", "unknown actuator 'Q1'; movable joints are: R1, P1"),
                         ("platform_mount", "unknown actuator 'platform_mount'"),
                         ("P1,P1", "actuator 'P1' is listed twice")]:
        yield flag(f"actuators-{acts}", [A, "3rps", "--actuators", acts, *NO_FIN], 2, [phrase],
                   _mech_call(lambda us, m, a=acts: us.analyse(m, actuators=a.split(","),
                                                               finite=False)))
    # --platform / --base naming no link, the same link, or a base that moves
    links3 = "base, platform, leg1_lower"
    for cid, argv, names, kw in [
            ("platform-unknown", ["--platform", "ghost"],
             ["the platform link 'ghost' you gave is not a link of 3rps; links are: " + links3],
             {"platform": "ghost"}),
            ("base-unknown", ["--base", "ghost"],
             ["the base link 'ghost' you gave is not a link of 3rps; links are: " + links3],
             {"base": "ghost"}),
            ("platform-is-base", ["--platform", "base", "--base", "base"],
             ["the platform 'base' cannot be the base; choose two different links"],
             {"platform": "base", "base": "base"}),
            ("base-moves", ["--base", "leg1_upper"],
             ["base 'leg1_upper' moves relative to the URDF root 'base' (through joint(s) R1,"
              " P1)", "the base must be the root or a link fixed to it"],
             {"base": "leg1_upper"})]:
        yield flag(cid, [A, "3rps", *argv, *NO_FIN], 2, names,
                   lambda d, kw=kw: __import__("urdfscrew").load("3rps", **kw))
    # analysis and assembly failures reached from flags
    yield flag("unreachable-actuator-values", [A, "3rps", "--actuator-values", "10", "0", "0",
                                               *NO_FIN], 1,
               ["3rps: cannot close loop", "unreachable"],
               _mech_call(lambda us, m: m.assemble(actuators=[10, 0, 0])))
    # three values for the five-bar's two freedoms (issue 24), inconsistent by far more than
    # their rounding: refused with how far they are from consistent, never "unreachable"
    yield flag("overdetermined-actuator-values",
               [A, "fivebar", "--actuators", "R1_base,R2_base,R1_elbow", "--actuator-values",
                "0", "0", "0.5", *NO_FIN], 1,
               ["fivebar: the 3 actuator values over-determine the 2 freedoms", "from consistent"],
               lambda d: __import__("urdfscrew").load("fivebar").assemble(
                   actuators={"R1_base": 0.0, "R2_base": 0.0, "R1_elbow": 0.5}))
    yield flag("unreachable-pose", [A, "3rps", "--pose", "5", "5", "5", "0", "0", "0",
                                    *NO_FIN], 1,
               ["3rps: cannot reach the pose"],
               _mech_call(lambda us, m: m.assemble(pose=[5, 5, 5, 0, 0, 0])))


# ------------------------------------------------------------------------------------------
# sweep and draw: a subset of the file faults, and their own flags
# ------------------------------------------------------------------------------------------
def gen_sweep_draw(file_cases: list[Case]) -> Iterator[Case]:
    picked: dict[str, Case] = {}
    for c in file_cases:  # the first plain-file fault of each category
        if c.argv[0] == "analyse" and len(c.argv) == 2 and c.files and c.category not in picked:
            picked[c.category] = c
    for c in list(picked.values())[:12]:
        rel = c.argv[1]
        yield Case(f"sweep-file/{c.id}", "sweep-file", ("sweep", rel, *SWEEP_OK), c.code,
                   c.names, c.files, c.lib)
        yield Case(f"draw-file/{c.id}", "draw-file",
                   ("draw", rel, "--plot", "{dir}/fig.png"), c.code, c.names, c.files, c.lib)
    S = "sweep"
    p0, p1 = list(SWEEP_OK[1:7]), list(SWEEP_OK[8:14])

    def path_call(kind, a, b, steps):
        def call(d):
            import urdfscrew as us

            return us.linear_path(kind, a, b, steps)
        return call

    for steps in ["0", "-3"]:
        yield Case(f"sweep-flags/steps-{steps}", "sweep-flags",
                   (S, "3rps", "--from-pose", *p0, "--to-pose", *p1, "--steps", steps), 2,
                   (f"steps must be at least 1, got {steps}",),
                   lib=path_call("pose", [0, 0, .35, 0, 0, 0], [0, 0, .36, 0, 0, 0],
                                 int(steps)))
    for cid, argv, code, names in [
            ("steps-text", ["--from-pose", *p0, "--to-pose", *p1, "--steps", "x"], 2,
             ["--steps"]),
            ("no-path", [], 2, ["give a path: --from-pose/--to-pose"]),
            ("from-pose-alone", ["--from-pose", *p0], 2,
             ["--from-pose and --to-pose go together"]),
            ("to-actuators-alone", ["--to-actuators", "0", "0", "0"], 2,
             ["--from-actuators and --to-actuators go together"]),
            ("actuators-count", ["--from-actuators", "0", "0", "--to-actuators", "0", "0"], 2,
             ["--from-actuators/--to-actuators need 3 values each (P1, P2, P3)"]),
            ("to-pose-nan", ["--from-pose", *p0, "--to-pose", "0", "0", "nan", "0", "0", "0"],
             2, ["finite"]),
            ("trajectory-missing", ["--trajectory", "{dir}/none.csv"], 2,
             ["{dir}/none.csv: cannot read the trajectory"]),
            ("trajectory-directory", ["--trajectory", "{dir}"], 2,
             ["{dir}: the trajectory is a directory, not a regular file"]),
            ("workers-0", ["--from-pose", *p0, "--to-pose", *p1, "--workers", "0"], 2,
             ["workers must be at least 1, got 0"]),
            ("workers-text", ["--from-pose", *p0, "--to-pose", *p1, "--workers", "two"], 2,
             ["--workers", "two"]),
            ("plot-not-png", ["--from-pose", *p0, "--to-pose", *p1, "--plot", "x.pdf"], 2,
             ["--plot x.pdf: the output must be a .png file"]),
            ("csv-in-missing-dir", [*SWEEP_OK[:14], "--steps", "1", "--csv",
                                    "{dir}/no/dir/out.csv"], 2,
             ["{dir}/no/dir/out.csv: cannot write the CSV"])]:
        yield Case(f"sweep-flags/{cid}", "sweep-flags", (S, "3rps", *argv), code, tuple(names))
    for cid, content, names in [
            ("csv-too-short", b"t,x,y,z,roll,pitch,yaw\n0,0,0,0.35,0,0,0\n",
             ["a trajectory needs a header and at least 2 rows"]),
            ("csv-no-t", b"x,y,z,roll,pitch,yaw\n0,0,.35,0,0,0\n0,0,.36,0,0,0\n",
             ["the header needs a 't' column"]),
            ("csv-binary", b"\xff\xfe\x00\x01" * 20, ["not a text CSV file"]),
            ("csv-columns", b"t,a,b\n0,1,2\n1,2,3\n", ["columns a, b are neither"]),
            ("csv-bad-number", b"t,x,y,z,roll,pitch,yaw\n0,0,0,.35,0,0,0\n1,0,0,abc,0,0,0\n",
             ["line 3: expected 7 numbers"]),
            ("csv-t-decreasing", b"t,x,y,z,roll,pitch,yaw\n1,0,0,.35,0,0,0\n0,0,0,.36,0,0,0\n",
             ["t must be strictly increasing"]),
            # issue 22: a value too many was silently dropped
            ("csv-row-too-long", b"t,x,y,z,roll,pitch,yaw\n0,0,0,.35,0,0,0\n1,0,0,.36,0,0,0,9\n",
             ["line 3: 8 values for the 7 columns of the header"]),
            ("csv-row-too-short", b"t,x,y,z,roll,pitch,yaw\n0,0,0,.35,0,0,0\n1,0,0,.36,0,0\n",
             ["line 3: 6 values for the 7 columns of the header"]),
            # issue 22: --csv onto the trajectory overwrote it with the results
            ("csv-is-the-trajectory", b"t,x,y,z,roll,pitch,yaw\n0,0,0,.35,0,0,0\n1,0,0,.36,0,0,0\n",
             ["--csv {dir}/path.csv is the trajectory", "choose another output"])]:
        out = ("--csv", "{dir}/path.csv") if cid == "csv-is-the-trajectory" else ()
        yield Case(f"sweep-flags/{cid}", "sweep-flags",
                   (S, "3rps", "--trajectory", "{dir}/path.csv", *out), 2,
                   ("{dir}/path.csv" if cid != "csv-t-decreasing" else "t", *names),
                   (("path.csv", content),))
    D = "draw"
    for cid, argv, code, names in [
            ("no-out", [D, "3rps"], 2, ["--plot FIG.png is required"]),
            ("out-not-png", [D, "3rps", "--plot", "{dir}/fig.pdf"], 2,
             ["--plot {dir}/fig.pdf: the output must be a .png file"]),
            ("out-in-missing-dir", [D, "3rps", "--plot", "{dir}/no/dir/fig.png"], 2,
             ["{dir}/no/dir/fig.png: cannot write the figure"]),
            ("out-through-a-file", [D, "3rps", "--plot", "{dir}/afile/fig.png"], 2,
             ["{dir}/afile/fig.png: cannot write the figure"]),
            ("show-bogus", [D, "3rps", "--plot", "{dir}/fig.png", "--show", "bogus"], 2,
             ["--show", "bogus"]),
            ("q-length", [D, "3rps", "--plot", "{dir}/fig.png", "--q", "0"], 2,
             ["q has 1 values; this model needs 9"]),
            ("pose-nan", [D, "3rps", "--plot", "{dir}/fig.png", "--pose", "0", "0", "nan", "0",
                          "0", "0"], 2, ["pose must be finite"])]:
        yield Case(f"draw-flags/{cid}", "draw-flags", tuple(argv), code, tuple(names),
                   (("afile", b"x"),))


# ------------------------------------------------------------------------------------------
# Closed-chain formats of others (URDF+ and MJCF readers)
# ------------------------------------------------------------------------------------------
def _closed_chain_bases() -> tuple[str, str]:
    """The 5-bar, not assembled as drawn, as URDF+ and as MJCF (valid)."""
    import closed_chain_fixtures as ccf

    ours = ccf.unassembled(ccf.rendered("fivebar"), ccf.TURNED["fivebar"])
    return ccf.urdfplus_text(ours), ccf.mjcf_text(ours)


def gen_closed_chain_formats() -> Iterator[Case]:
    plus, mjcf = _closed_chain_bases()
    loop = "<loop name='R2_platform'>"

    def mutated_plus(cid, edit, names, code=1):
        root = ET.fromstring(plus)
        edit(root.find("loop"), root)
        return _file_case(f"urdfplus/{cid}", "urdfplus", ET.tostring(root), names, code)

    for bad in ("spherical", "ball", "", "Revolute"):
        yield mutated_plus(f"type-{bad or 'empty'}", lambda el, r, b=bad: el.set("type", b),
                           (loop, f"has type '{bad}'", "URDF+ loop types are revolute"))
    for side in ("predecessor", "successor"):
        yield mutated_plus(f"{side}-missing-link",
                           lambda el, r, s=side: el.find(s).set("link", "nope"),
                           (loop, f"{side} link 'nope' does not exist", "links are"))
        yield mutated_plus(f"{side}-removed",
                           lambda el, r, s=side: el.remove(el.find(s)),
                           (loop, f"has no <{side} link=...>"))
        for k, bad in enumerate(("1 2", "nan 0 0", "a b c")):
            yield mutated_plus(f"{side}-origin-{k}",
                               lambda el, r, s=side, b=bad: el.find(s).find("origin")
                               .set("xyz", b), (loop, f"{side} origin xyz='{bad}'"))
    yield mutated_plus("axis-zero", lambda el, r: el.find("axis").set("xyz", "0 0 0"),
                       (loop, "is a zero vector"))
    yield mutated_plus("coupling-no-ratio", lambda el, r: ET.SubElement(
        r, "coupling", {"name": "C"}).extend([ET.Element("predecessor", {"link": "proximal1"}),
                                              ET.Element("successor", {"link": "proximal2"})]),
                       ("<coupling name='C'> needs <ratio value",))
    yield mutated_plus("cannot-close", lambda el, r: el.find("successor").find("origin")
                       .set("xyz", "5 0 0"), ("cannot mount the mechanism",
                                              "worst at loop 'R2_platform'"))

    def mutated_mjcf(cid, old, new, names):
        assert old in mjcf, old
        return _file_case(f"mjcf/{cid}", "mjcf", mjcf.replace(old, new, 1).encode(), names,
                          name="model.xml")

    # After our "FILE: MuJoCo cannot compile the MJCF: " the words are MuJoCo's.
    mujoco = "{dir}/model.xml: MuJoCo cannot compile the MJCF: "
    yield mutated_mjcf("site-missing", 'site1="R2_platform_s1"', 'site1="nope"', (mujoco,))
    yield mutated_mjcf("body-missing", '<connect name="R2_platform" site1="R2_platform_s1"'
                       ' site2="R2_platform_s2"/>',
                       '<connect name="R2_platform" body1="distal2" body2="nope" anchor="0 0 0"/>',
                       (mujoco,))
    yield mutated_mjcf("misspelt-element", "<connect ", "<conect ", (mujoco,))
    yield mutated_mjcf("coupling-cycle", "</equality>",
                       '<joint joint1="R2_elbow" joint2="R1_elbow"/>'
                       '<joint joint1="R1_elbow" joint2="R2_elbow"/></equality>',
                       ("joint equalities couple joints 'R2_elbow', 'R1_elbow' in a cycle",))
    yield mutated_mjcf("polynomial-coupling", "</equality>",
                       '<joint name="cpl" joint1="R2_elbow" joint2="R1_elbow"'
                       ' polycoef="0 1 0 0.5 0"/></equality>',
                       ("equality 'cpl'", "polynomial of degree 3", "only linear"))
    yield mutated_mjcf("tendon-equality", "<equality>",
                       '<tendon><fixed name="t"><joint joint="R1_elbow" coef="1"/></fixed>'
                       '</tendon><equality><tendon name="te" tendon1="t"/>',
                       ("equality 'te' is a tendon equality",))
    yield mutated_mjcf("cannot-close", '<site name="R2_platform_s2" pos="0.0 0.0 0.0"',
                       '<site name="R2_platform_s2" pos="3.0 0.0 0.0"',
                       ("cannot mount the mechanism", "worst at loop 'R2_platform'"))


# ------------------------------------------------------------------------------------------
# The corpus
# ------------------------------------------------------------------------------------------
def _lib_load_loops(rel: str, loops: str | None = None, closing: str = "point"):
    """The library path of ``urdfscrew analyse FILE --loops Y --closing C``."""

    def call(d: Path):
        import urdfscrew as us

        mech = us.load(f"{d}/{rel}", loops=None if loops is None else f"{d}/{loops}",
                       closing=closing)
        return us.analyse(mech, finite=False)

    return call


def gen_closed_chain_files() -> Iterator[Case]:
    """Closed-chain formats of others: example-parallel-robots YAML faults, onshape-to-robot
    closing pairs that cannot close."""
    import reader_fixtures as fx

    files = fx.epr_files(fx.five_bar())
    urdf, yaml = files["robot.urdf"].encode(), files["robot.yaml"]
    edits = {
        "missing-frame": (yaml.replace("closedloop1_B", "closedloop9_B"),
                          "no frame 'closedloop9_B'"),
        "closure-type": (yaml.replace("'3d'", "'4d'"), "unknown type '4d'"),
        "unequal-type": (yaml.replace("type: ['3d']", "type: ['3d', '6d']"),
                         "'type' has 2 entries and 'closed_loop' 1 pairs"),
        "unequal-substitutions": (yaml + "joint_name: [free1, free2]\njoint_type: [FIXED]\n",
                                  "'joint_name' has 2 entries and 'joint_type' 1"),
        "joint-type": (yaml + "joint_name: [free1]\njoint_type: [BALL]\n",
                       "unknown joint_type 'BALL'"),
        "motor": (yaml.replace("'mot2'", "'mot3'"), "name_mot 'mot3'"),
        "malformed": ("closed_loop: [[a, b]\n", "robot.yaml: malformed YAML"),  # PyYAML's after
    }
    for key, (text, phrase) in edits.items():
        yield Case(f"epr/{key}", "epr", ("analyse", "{dir}/robot.urdf"), 1,
                   ("{dir}/robot.yaml", phrase),
                   (("robot.urdf", urdf), ("robot.yaml", text.encode())),
                   _lib_load("robot.urdf"))
    far = re.sub(r'(<child link="closedloop1_B"/><origin xyz=")[^"]*', r"\g<1>10 0 0",
                 files["robot.urdf"]).encode()
    yield Case("epr/cannot-mount", "epr", ("analyse", "{dir}/robot.urdf"), 1,
               ("closedloop1_A~closedloop1_B", "residual"),
               (("robot.urdf", far), ("robot.yaml", yaml.encode())), _lib_load("robot.urdf"))
    onshape = fx.onshape_text(fx.five_bar())
    one_body = onshape.replace('<parent link="dist2"/><child link="closing_coupler_2"/>',
                               '<parent link="dist1"/><child link="closing_coupler_2"/>')
    yield _file_case("onshape/one-body", "onshape", one_body.encode(),
                     ("closing_coupler_1", "same rigid body"))
    far_onshape = re.sub(r'(<child link="closing_coupler_2"/><origin xyz=")[^"]*',
                         r"\g<1>10 0 0", onshape)
    yield _file_case("onshape/cannot-mount", "onshape", far_onshape.encode(),
                     ("cannot mount", "closing_coupler", "residual"))
    yield Case("epr/loops-missing", "epr",
               ("analyse", "{dir}/robot.urdf", "--loops", "{dir}/none.yaml"), 2,
               ("{dir}/none.yaml", "no such file"), (("robot.urdf", urdf),),
               _lib_load_loops("robot.urdf", "none.yaml"))


def gen_sdf() -> Iterator[Case]:
    """SDFormat files (the 5-bar written as SDF) and Gazebo joints in an URDF, each broken."""
    import reader_fixtures as fx
    import sdf_fixtures as sf

    sdf = sf.mech_sdf(fx.five_bar())
    coupler = '<joint name="coupler" type="ball"><parent>dist1</parent>'
    assert coupler in sdf

    def mutated(cid, old, new, names):
        assert old in sdf, old
        return _file_case(f"sdf/{cid}", "sdf", sdf.replace(old, new, 1).encode(), names,
                          name="model.sdf")

    yield mutated("gearbox", coupler, coupler.replace('"ball"', '"gearbox"'),
                  ("joint 'coupler' has type 'gearbox'",))
    yield mutated("unknown-type", coupler, coupler.replace('"ball"', '"spherical"'),
                  ("joint 'coupler' has type 'spherical'", "the SDF joint types read are"))
    yield mutated("missing-link", "<parent>dist1</parent>", "<parent>nope</parent>",
                  ("no link or frame named 'nope'", "links are: base"))
    twin = ('<sdf version="1.10"><model name="twin"><link name="base"/><link name="a"/>'
            + "".join(f'<joint name="{n}" type="screw"><parent>base</parent><child>a</child>'
                      "</joint>" for n in ("H1", "H2")) + "</model></sdf>")
    yield _file_case("sdf/screw-loop", "sdf", twin.encode(),
                     ("joint 'H2' (screw) closes a loop", "no other joint of the loop"),
                     name="model.sdf")
    yield mutated("include-unresolved", "</model></sdf>",
                  "<include><uri>model://nowhere</uri></include></model></sdf>",
                  ("<include> of 'model://nowhere': no such model", "GZ_SIM_RESOURCE_PATH"))
    yield mutated("include-remote", "</model></sdf>",
                  "<include><uri>https://example.com/m</uri></include></model></sdf>",
                  ("only local files are read",))
    yield mutated("free-body", "</model></sdf>", '<link name="loose"/></model></sdf>',
                  ("link 'loose' is joined to the base 'base' by no chain of joints",))
    urdf = fx.onshape_text(fx.five_bar()).replace("</robot>", (
        '<gazebo><joint name="gz" type="ball"><parent>dist1</parent><child>nope</child>'
        "</joint></gazebo></robot>"))
    yield _file_case("gazebo/missing-link", "gazebo", urdf.encode(),
                     ("<gazebo> joint 'gz': link 'nope' does not exist",))


FILE_GENERATORS = (gen_empty, gen_binary, gen_truncated, gen_wrong_root, gen_duplicates,
                   gen_missing_links, gen_two_parents, gen_cycles, gen_numbers, gen_axes,
                   gen_types, gen_loop_joints, gen_cannot_close, gen_mechanism, gen_actuators,
                   gen_mimic, gen_structure, gen_urdfdom, gen_limits,
                   gen_closed_chain_formats, gen_sdf)


def gen_convert() -> Iterator[Case]:
    """``convert``: a wrong output extension, an unwritable output, bad link options."""
    def call(out, **kw):
        def run(d):
            import urdfscrew as us
            from urdfscrew.mechanism.urdf_writer import urdf_from_mechanism, write_urdf

            mech = us.load("3rps", **kw)
            return write_urdf(urdf_from_mechanism(mech), out.replace("{dir}", str(d)))
        return run

    C = "convert"
    for cid, argv, names, lib, same in [
            ("out-not-urdf", [C, "3rps", "{dir}/out.xml"],
             ["{dir}/out.xml: the output must be a .urdf file"], call("{dir}/out.xml"), True),
            ("out-no-extension", [C, "3rps", "{dir}/out"],
             ["{dir}/out: the output must be a .urdf file"], call("{dir}/out"), True),
            ("out-in-missing-dir", [C, "3rps", "{dir}/no/dir/out.urdf"],
             ["{dir}/no/dir/out.urdf: cannot write the file"], call("{dir}/no/dir/out.urdf"),
             False),
            ("out-through-a-file", [C, "3rps", "{dir}/afile/out.urdf"],
             ["{dir}/afile/out.urdf: cannot write the file"], call("{dir}/afile/out.urdf"),
             False),
            ("platform-unknown", [C, "3rps", "{dir}/out.urdf", "--platform", "ghost"],
             ["the platform link 'ghost' you gave is not a link of 3rps"],
             call("{dir}/out.urdf", platform="ghost"), True),
            ("no-out", [C, "3rps"], ["OUT.urdf"], None,
             True),
            # issue 22: convert m.urdf m.urdf overwrote its input (visuals, comments lost)
            ("out-is-the-model", [C, "{dir}/model.urdf", "{dir}/model.urdf"],
             ["the output {dir}/model.urdf is the model file", "choose another output"], None,
             True),
            ("out-is-the-model-spelt-otherwise", [C, "{dir}/model.urdf", "{dir}/./model.urdf"],
             ["the output {dir}/./model.urdf is the model file ({dir}/model.urdf)"], None,
             True)]:
        files = (("afile", b"not a folder"),) if "afile" in cid else ()
        if "is-the-model" in cid:
            files = (("model.urdf", rendered("3rps").encode()),)
        yield Case(f"convert/{cid}", "convert", tuple(argv), 2, tuple(names), files, lib, same)


@functools.cache
def corpus() -> tuple[Case, ...]:
    """Every case, in a deterministic order, ids unique."""
    cases: list[Case] = []
    for gen in FILE_GENERATORS:
        cases += gen()
    file_cases = list(cases)
    cases += gen_closed_chain_files()
    cases += gen_xacro()
    cases += gen_hostile()
    cases += gen_crashes()
    cases += gen_paths()
    cases += gen_flags()
    cases += gen_sweep_draw(file_cases)
    cases += gen_convert()
    ids = [c.id for c in cases]
    dup = {i for i in ids if ids.count(i) > 1}
    assert not dup, f"duplicate case ids: {sorted(dup)}"
    return tuple(cases)


def case_dir(root: Path, index: int) -> Path:
    return root / f"case{index:04d}"


def write_cases(root: Path, cases: tuple[Case, ...]) -> dict[str, Path]:
    """Write every case's files under ``root``; returns id -> case folder."""
    import shutil

    out = {}
    for i, c in enumerate(cases):
        d = case_dir(root, i)
        d.mkdir(parents=True)
        for rel, content in c.files:
            p = d / rel
            if content is None:
                p.mkdir(parents=True, exist_ok=True)
            elif content == b"<copy models>":
                shutil.copytree(MODELS, p, ignore=shutil.ignore_patterns("__pycache__"))
            else:
                p.parent.mkdir(parents=True, exist_ok=True)
                p.write_bytes(content)
        if c.chmod:
            os.chmod(d / c.chmod, 0)
        out[c.id] = d
    return out


# ------------------------------------------------------------------------------------------
# The driver: many cases through urdfscrew.cli.main.main in one process
# ------------------------------------------------------------------------------------------
def _run_captured(argv: list[str]) -> tuple[object, str, str]:
    import sys
    import tempfile
    import traceback

    from urdfscrew.cli.main import main

    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        sys.stdout.flush()
        sys.stderr.flush()
        saved = os.dup(1), os.dup(2)
        os.dup2(out.fileno(), 1)
        os.dup2(err.fileno(), 2)
        sys.argv = ["urdfscrew", *argv]
        try:
            code: object = main()
        except SystemExit as exc:
            code = exc.code
        except BaseException:  # an uncaught exception: what python -m urdfscrew would show
            traceback.print_exc()
            code = "uncaught"
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
        out.seek(0)
        err.seek(0)
        return code, out.read().decode("utf-8", "replace"), err.read().decode("utf-8",
                                                                                "replace")


def _driver() -> None:
    import json
    import sys
    import time

    job = json.loads(sys.stdin.read())
    real_out = os.fdopen(os.dup(1), "w")
    for cid, argv in job["cases"]:
        start = time.monotonic()
        code, out, err = _run_captured(argv)
        real_out.write(json.dumps({"id": cid, "code": code, "stdout": out, "stderr": err,
                                   "seconds": time.monotonic() - start}) + "\n")
        real_out.flush()


if __name__ == "__main__":
    _driver()
