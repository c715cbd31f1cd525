"""Bad input: a generated corpus of malformed files and command lines (tests/bad_inputs.py).

Every case must give exit code 2 (usage) or 1 (input or analysis failure), exactly one line on
stderr starting ``urdfscrew: error:`` that names the file or argument at fault and the element,
no traceback, and nothing on stdout; the library must raise a :class:`urdfscrew.UrdfScrewError`
whose message (for the load path) is the CLI line without its prefix.

How the command line is exercised (2 cores, ~0.3 s of imports per process):

- every case runs through ``urdfscrew.cli.main.main()`` with a fresh ``sys.argv``, in two driver
  subprocesses (``python tests/bad_inputs.py``) that capture file descriptors 1 and 2, so that
  output written by native code (urdfdom) is seen too;
- a deterministic sample (the first and the last case of every category, 60 runs)
  runs as real ``python -m urdfscrew`` subprocesses and must print exactly what the driver saw;
- ``pytest --long`` runs every case as a ``python -m urdfscrew`` subprocess.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import bad_inputs as bi
import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.formats.models import (
    example_robot_data_robots,
    package_map,
    read_model_text,
    resolve_model,
)
from urdfscrew.formats.xacro_rendering import render_xacro

CASES = {c.id: c for c in bi.corpus()}
IDS = list(CASES)
LIB_IDS = [c.id for c in CASES.values() if c.lib is not None]
PREFIX = "urdfscrew: error: "


def sample_ids() -> list[str]:
    """The first and the last case of every category (corpus order)."""
    by_cat: dict[str, list[str]] = {}
    for c in CASES.values():
        by_cat.setdefault(c.category, []).append(c.id)
    out: list[str] = []
    for ids in by_cat.values():
        out += dict.fromkeys([ids[0], ids[-1]])
    return out


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "sub_id" in metafunc.fixturenames:
        ids = IDS if metafunc.config.getoption("--long") else sample_ids()
        metafunc.parametrize("sub_id", ids, ids=ids)


def run_module(argv: list[str], timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "urdfscrew", *argv], capture_output=True,
                          text=True, timeout=timeout)


# --------------------------------------------------------------------------------------------
# Fixtures: the case folders, the driver's results, the subprocess sample's results
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def case_dirs(tmp_path_factory) -> dict[str, Path]:
    return bi.write_cases(tmp_path_factory.mktemp("bad_inputs"), bi.corpus())


def _drive(jobs: list[list]) -> list[dict]:
    res = subprocess.run([sys.executable, str(Path(bi.__file__))], input=json.dumps(
        {"cases": jobs}), capture_output=True, text=True, timeout=1200)
    assert res.returncode == 0, res.stderr
    return [json.loads(line) for line in res.stdout.splitlines()]


@pytest.fixture(scope="module")
def driver_results(case_dirs) -> dict[str, dict]:
    jobs = [[cid, CASES[cid].argv_in(case_dirs[cid])] for cid in IDS]
    halves = [jobs[0::2], jobs[1::2]]  # two cores: two drivers
    with ThreadPoolExecutor(2) as pool:
        parts = list(pool.map(_drive, halves))
    out = {r["id"]: r for part in parts for r in part}
    assert set(out) == set(IDS)
    return out


@pytest.fixture(scope="module")
def subprocess_results(request, case_dirs) -> dict[str, subprocess.CompletedProcess]:
    ids = IDS if request.config.getoption("--long") else sample_ids()
    with ThreadPoolExecutor(2) as pool:
        done = pool.map(lambda cid: run_module(CASES[cid].argv_in(case_dirs[cid])), ids)
        return dict(zip(ids, done, strict=True))


def check_one_line_error(case: bi.Case, d: Path, code, out: str, err: str) -> str:
    """The checks every case must pass; returns the error line."""
    assert "Traceback" not in err, err
    assert code == case.code, (code, err)
    assert out == "", out
    lines = err.splitlines()
    assert len(lines) == 1, err
    line = lines[0]
    assert line.startswith(PREFIX), line
    for name in case.names_in(d):
        assert name in line, (name, line)
    for text in case.absent:  # nothing leaked: a secret file's text, a bomb's expansion
        assert text not in line and text not in out, (text, line[:300])
    for rel in case.not_written:  # nothing written by a payload
        assert not (d / rel).exists(), rel
    return line


# --------------------------------------------------------------------------------------------
# The corpus itself
# --------------------------------------------------------------------------------------------
def test_corpus_is_generated_large_and_covers_every_fault_of_the_issue():
    assert len(CASES) >= 200
    cats = {c.category for c in CASES.values()}
    wanted = {"empty", "binary", "truncated", "root", "duplicate", "missing-link",
              "two-parents", "cycle", "numbers", "zero-axis", "joint-type", "loop-joint",
              "mechanism", "actuator", "xacro-syntax", "xacro-undefined", "xacro-missing-arg",
              "cannot-close", "path", "flags", "sweep-file", "draw-file", "xacro-escape",
              "xacro-bomb", "xacro-code", "yaml-bomb", "control-chars"}
    assert wanted <= cats, wanted - cats
    # every joint in turn gets each of the bad numbers in each of its xyz/rpy/axis
    numbers = [c for c in CASES.values() if c.category == "numbers"]
    for jn, jt in bi.joints("3rps"):
        attrs = 2 if jt == "fixed" else 3
        mine = [c for c in numbers if c.id.startswith(f"numbers/{jn}-")]
        assert len(mine) == attrs * (len(bi.BAD_NUMBERS) + 1), jn
    assert len(sample_ids()) >= 60
    assert sum(c.argv[:1] in (("sweep",), ("draw",)) for c in CASES.values()) >= 20


def test_corpus_is_deterministic():
    bi.corpus.cache_clear()
    again = bi.corpus()
    assert [(c.id, c.argv, c.files) for c in again] == [
        (c.id, c.argv, c.files) for c in CASES.values()]


def test_the_bases_are_valid():
    # The mutations are faults only because their bases are valid.
    for model in ("3rps", "3upu", "3rrr"):
        mech = us.Mechanism.from_urdf_string(bi.rendered(model), model)
        a = us.analyse(mech, finite=False)
        assert a.mobility.dof in (3, 4)
    rc = main(["analyse", "3rps", "--no-finite", "--json"])
    assert rc == 0


# --------------------------------------------------------------------------------------------
# Every case through the CLI (in the driver) and through the library
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("cid", IDS)
def test_cli_gives_one_line_and_the_right_exit_code(cid, case_dirs, driver_results):
    r = driver_results[cid]
    check_one_line_error(CASES[cid], case_dirs[cid], r["code"], r["stdout"], r["stderr"])
    if CASES[cid].max_seconds is not None:  # hostile inputs end in bounded time
        assert r["seconds"] < CASES[cid].max_seconds, r["seconds"]


@pytest.mark.parametrize("cid", LIB_IDS)
def test_library_raises_the_same_error(cid, case_dirs, driver_results):
    case = CASES[cid]
    with pytest.raises(us.UrdfScrewError) as info:
        case.lib(case_dirs[cid])
    exc = info.value
    msg = str(exc)
    assert "\n" not in msg
    if case.same_message:
        assert isinstance(exc, us.UsageError) == (case.code == 2), type(exc)
        if case.code == 1:
            assert isinstance(exc, (us.ModelError, us.AssemblyError, us.AnalysisError))
        assert driver_results[cid]["stderr"].rstrip("\n") == PREFIX + msg


def test_file_faults_are_model_errors_with_their_source(case_dirs):
    # ModelError keeps the file at fault in .source.
    for case in CASES.values():
        if case.category in ("numbers", "truncated", "duplicate") and case.argv[0] == "analyse":
            d = case_dirs[case.id]
            with pytest.raises(us.ModelError) as info:
                case.lib(d)
            assert info.value.source == str(d / "model.urdf")


# --------------------------------------------------------------------------------------------
# Real subprocesses: python -m urdfscrew
# --------------------------------------------------------------------------------------------
def test_subprocess(sub_id, case_dirs, subprocess_results, driver_results):
    res = subprocess_results[sub_id]
    line = check_one_line_error(CASES[sub_id], case_dirs[sub_id], res.returncode, res.stdout,
                                res.stderr)
    assert line + "\n" == driver_results[sub_id]["stderr"]


DEBUG_CASES = ["numbers/R2-origin-xyz-nan", "urdfdom/R1-no-limit", "flags/q-length-1",
               "flags/type--q", "xacro-missing-arg/3rps-h", "cannot-close/3rrr-R2_platform-5_0_0",
               "structure/one-link"]


@pytest.mark.parametrize("cid", DEBUG_CASES)
def test_debug_shows_the_traceback(cid, case_dirs):
    case = CASES[cid]
    res = run_module(["--debug", *case.argv_in(case_dirs[cid])])
    assert res.returncode == 1  # an uncaught exception
    assert "Traceback (most recent call last)" in res.stderr
    kind = "UsageError" if case.code == 2 else ("AssemblyError" if "cannot-close" in cid else (
        "AnalysisError" if "one-link" in cid else "ModelError"))
    assert f"urdfscrew.errors.{kind}" in res.stderr
    assert not res.stderr.startswith(PREFIX)


def test_debug_in_process_raises(case_dirs):
    case = CASES["truncated/at-10"]
    with pytest.raises(us.ModelError):
        main(["--debug", *case.argv_in(case_dirs[case.id])])


# --------------------------------------------------------------------------------------------
# Faults found by the corpus, fixed in the library (regressions)
# --------------------------------------------------------------------------------------------
def test_axis_without_xyz_is_refused_not_read_as_zero():
    # urdfdom reads <axis/> without xyz as the zero vector, so Pinocchio's joint did not move
    # while description.py assumed the URDF default 1 0 0: the analysis ran on a dead joint
    # (with a NumPy warning). Now refused, naming the joint.
    root = ET.fromstring(bi.rendered("3rps"))
    bi.find(root, "joint", "R2").find("axis").attrib.pop("xyz")
    with pytest.raises(us.ModelError, match="joint 'R2': <axis> has no xyz attribute"):
        us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"))
    # Omitting <axis> altogether is the URDF default, accepted.
    root = ET.fromstring(bi.rendered("3rps"))
    j = bi.find(root, "joint", "R2")
    j.remove(j.find("axis"))
    mech = us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"))
    scr = {s.label: s.screw for s in mech.joint_screws(mech.reference_q())}
    assert np.linalg.norm(scr["R2"].vector[:3]) == pytest.approx(1.0)


def test_urdfdom_console_output_becomes_part_of_the_one_line_error(capfd):
    # urdfdom writes "Error: ... at line N in FILE" lines on fd 2 (outside Python's sys.stderr):
    # they are captured and the first messages go into the ModelError.
    root = ET.fromstring(bi.rendered("3rps"))
    bi.find(root, "joint", "R2").find("limit").set("lower", "nan")
    with pytest.raises(us.ModelError) as info:
        us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"), "m.urdf")
    # Our contract: our prefix, the joint's name, one line (the rest is urdfdom's wording).
    msg = str(info.value)
    assert msg.startswith("m.urdf: Pinocchio cannot read the URDF: ") and "\n" not in msg
    assert "R2" in msg[len("m.urdf: Pinocchio cannot read the URDF: "):]
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_strict_number_syntax_matches_urdfdom():
    # Python's float() takes "1_0" (10), full-width digits and "0x1"; urdfdom does not. Refused
    # the same way in tree joints and in loop joints (which only urdfscrew reads).
    for value in ["1_0 0 0", "\uff11 0 0", "0x1 0 0"]:
        root = ET.fromstring(bi.rendered("3rps"))
        bi.find(root, "loop_joint", "S2").find("link1").set("xyz", value)
        with pytest.raises(us.ModelError, match="is not 3 numbers"):
            us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"))
    # the spellings URDF files use are still read
    root = ET.fromstring(bi.rendered("3rps"))
    bi.find(root, "loop_joint", "S2").find("link2").set("xyz", "+.5e-1 -0 1.")
    mech = us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"))
    assert mech.loop_joints[0].xyz2 == (0.05, 0.0, 1.0)


def test_cycle_message_names_links_and_joints_on_the_cycle():
    # R1's parent set to leg1_upper: leg1_lower -P1-> leg1_upper -R1-> leg1_lower. The platform
    # (downstream of the cycle, first in file order) used to be named as "on" the cycle.
    root = ET.fromstring(bi.rendered("3rps"))
    bi.find(root, "joint", "R1").find("parent").set("link", "leg1_upper")
    with pytest.raises(us.ModelError) as info:
        us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"))
    assert "cycle through link 'leg1_upper' (joints P1, R1)" in str(info.value)


def test_huge_configuration_values_are_usage_errors_without_numpy_warnings(recwarn):
    mech = us.load("3rps")
    with pytest.raises(us.UsageError, match=r"q values must lie within ±1e\+09"):
        mech.assemble(q=[1e300] * 9)
    with pytest.raises(us.UsageError, match=r"pose values must lie within"):
        mech.assemble(pose=[0, 0, 1e308, 0, 0, 0])
    with pytest.raises(us.UsageError, match=r"actuator value for 'P1' must lie within"):
        mech.assemble(actuators=[1e300, 0, 0])
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]
    # 1e9 is the limit, as for coordinates in the file (description.MAX_COORDINATE)
    with pytest.raises(us.AssemblyError):
        mech.assemble(actuators=[1e9, 0, 0])


def test_env_substitution_message_is_not_doubled(tmp_path):
    p = tmp_path / "m.urdf.xacro"
    p.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                 '<link name="$(env URDFSCREW_SURELY_UNSET_VARIABLE)"/></robot>')
    with pytest.raises(us.ModelError) as info:
        us.load(str(p))
    # Our contract, in our words (xacro's own wording changes between its releases): the file,
    # the variable named once, and how to fix it.
    msg = str(info.value)
    assert msg.startswith(f"{p}: environment variable 'URDFSCREW_SURELY_UNSET_VARIABLE'"
                          " is not set;")
    assert msg.count("URDFSCREW_SURELY_UNSET_VARIABLE") == 3  # named, $(env ...), $(optenv ...)
    assert "\n" not in msg


def test_actuator_message_lists_what_is_accepted():
    root = ET.fromstring(bi.rendered("3rps"))
    ET.SubElement(root, "actuator", joint="P7")
    with pytest.raises(us.ModelError) as info:
        us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"))
    assert str(info.value).endswith("(revolute, continuous or prismatic): R1, P1, S1_x, S1_y,"
                                    " S1_z, R2, P2, R3, P3")


# --------------------------------------------------------------------------------------------
# Universal loop joints whose axes are not perpendicular at the drawn configuration
# --------------------------------------------------------------------------------------------
# Decision: description.py does not refuse an axis2 parallel to axis. The two axes are written
# in different frames (axis in link1's joint frame, axis2 in link2's), whose relative
# orientation is a configuration variable, so the file alone cannot say that they are parallel;
# "first axis ⊥ second" is one of the universal joint's closure equations (a · R a2 = 0,
# docs/mechanism-format.md) and assembly enforces it. What must hold: assembly either closes the
# loop with the axes perpendicular, or fails with an AssemblyError naming the joint.
@pytest.mark.parametrize("axis2", ["0 1 0", "0 1 1e-6", "0 1 0.01", "0 0.1 1", "1 0 0"])
@pytest.mark.parametrize("joint", ["Up2", "Up3"])
def test_universal_axes_are_made_perpendicular_or_assembly_fails(joint, axis2):
    root = ET.fromstring(bi.rendered("3upu"))
    bi.find(root, "loop_joint", joint).find("axis2").set("xyz", axis2)
    mech = us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"), "u.urdf")
    k = [lj.name for lj in mech.loop_joints].index(joint)
    lj = mech.loop_joints[k]
    try:
        state = mech.assemble()
    except us.AssemblyError as exc:
        assert f"cannot close loop '{joint}'" in str(exc)
        assert exc.residuals[joint] > 1e-3
        return
    mech.update(state.q)
    m1, m2 = mech.loop_frames(k)
    a, b = m1.rotation @ np.array(lj.axis), m2.rotation @ np.array(lj.axis2)
    assert abs(a @ b) < 1e-9
    assert np.linalg.norm(m1.translation - m2.translation) < 1e-9


def test_universal_with_exactly_parallel_axes_fails_through_the_cli(tmp_path, capsys):
    root = ET.fromstring(bi.rendered("3upu"))
    bi.find(root, "loop_joint", "Up2").find("axis2").set("xyz", "0 1 0")
    p = tmp_path / "u.urdf"
    p.write_text(ET.tostring(root, encoding="unicode"))
    assert main(["analyse", str(p)]) == 1
    out, err = capsys.readouterr()
    assert out == ""
    assert err.startswith(f"{PREFIX}{p}: cannot close loop 'Up2': residual")
    assert len(err.splitlines()) == 1


# --------------------------------------------------------------------------------------------
# xacro confinement through the command line: $(find) refusals and accepted packages
# --------------------------------------------------------------------------------------------
NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
PLATFORM_MODEL = (
    '<xacro:include filename="$(find {pkg})/{macros}"/>'
    '<xacro:body name="base"/><xacro:body name="top"/>'
    '<xacro:revolute_joint name="J" parent="base" child="top" axis="0 0 1"/>'
    '<mechanism base="base" platform="top"/>')


def write_xacro(folder: Path, body: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / "m.urdf.xacro"
    p.write_text(f'<?xml version="1.0"?>\n<robot name="r" {NS}>\n{body}\n</robot>\n')
    return p


@pytest.mark.parametrize(("pkg", "macros"), [("urdfscrew", "macros.urdf.xacro"),
                                             ("urdfscrew_models", "macros.urdf.xacro"),
                                             ("3rps", "../macros.urdf.xacro")])
def test_find_of_the_bundled_models_is_accepted(tmp_path, capsys, pkg, macros):
    # (a bundled model's own name gives its folder, hence ../macros.urdf.xacro)
    p = write_xacro(tmp_path / "somewhere", PLATFORM_MODEL.format(pkg=pkg, macros=macros))
    assert main(["analyse", str(p), "--no-finite", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["mobility"]["platform"] == 1


def test_find_of_the_models_own_folder_and_its_parent_is_accepted(tmp_path, capsys):
    (tmp_path / "pkgroot" / "urdf").mkdir(parents=True)
    (tmp_path / "pkgroot" / "parts.xacro").write_text(
        f'<robot {NS}><xacro:macro name="body" params="name"><link name="${{name}}"/>'
        "</xacro:macro></robot>")
    (tmp_path / "pkgroot" / "urdf" / "more.xacro").write_text(
        f'<robot {NS}><link name="extra"/></robot>')
    body = ('<xacro:include filename="$(find pkgroot)/parts.xacro"/>'
            '<xacro:include filename="$(find urdf)/more.xacro"/>'
            '<xacro:body name="base"/><xacro:body name="top"/>'
            '<joint name="F" type="fixed"><parent link="base"/><child link="extra"/></joint>'
            '<joint name="J" type="prismatic"><parent link="base"/><child link="top"/>'
            '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
            '<mechanism base="base" platform="top"/>')
    p = write_xacro(tmp_path / "pkgroot" / "urdf", body)
    assert main(["analyse", str(p), "--no-finite", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["mobility"]["type"] == "1T0R"


@pytest.mark.skipif(example_robot_data_robots() is None, reason="needs example-robot-data")
@pytest.mark.parametrize(("pkg", "sub"), [("example-robot-data", ""),
                                          ("example_robot_data", ""),
                                          ("ur_description", "ur_description"),
                                          ("panda_description", "panda_description")])
def test_find_of_example_robot_data_is_accepted(tmp_path, capsys, pkg, sub):
    # <mechanism> attributes other than base/platform are ignored: a harmless place to use it.
    body = ('<link name="base"/><link name="top"/>'
            '<joint name="J" type="revolute"><parent link="base"/><child link="top"/>'
            '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
            f'<mechanism base="base" platform="top" where="$(find {pkg})"/>')
    p = write_xacro(tmp_path / "mine", body)
    assert main(["analyse", str(p), "--no-finite", "--json"]) == 0, capsys.readouterr().err
    assert json.loads(capsys.readouterr().out)["mobility"]["platform"] == 1
    where = ET.fromstring(render_xacro(p, packages=package_map())).find("mechanism").get("where")
    assert Path(where) == example_robot_data_robots() / sub


@pytest.mark.parametrize("pkg", ["ros_pkg_not_here", "..", "grandparent", "xacro",
                                 "pinocchio", "etc"])
def test_find_of_any_other_package_is_refused(tmp_path, capsys, pkg):
    # model at .../grandparent/parent/own/m.urdf.xacro: "own" and "parent" are accepted,
    # "grandparent" (two levels up) is not
    p = write_xacro(tmp_path / "grandparent" / "parent" / "own", f'<link name="$(find {pkg})"/>')
    assert main(["analyse", str(p)]) == 1
    out, err = capsys.readouterr()
    assert out == ""
    assert len(err.splitlines()) == 1
    assert err.startswith(f"{PREFIX}{p}: $(find {pkg}): unknown package '{pkg}'; urdfscrew"
                          " resolves only ")
    accepted = err.split("resolves only ")[1].split(" and example-robot-data's")[0].split(", ")
    assert {"own", "parent", "urdfscrew", "urdfscrew_models", "3rps", "6ups"} <= set(accepted)
    assert "grandparent" not in accepted
    assert err.rstrip().endswith("and example-robot-data's *_description packages")


def test_find_refusal_of_a_bundled_model_variant(tmp_path):
    # The refusal also applies to the bundled models rendered from a copy: a copy of 3rps whose
    # include goes through an unknown package.
    text = (bi.MODELS / "3rps" / "3rps.urdf.xacro").read_text().replace(
        "../macros.urdf.xacro", "$(find other_robot_pkg)/macros.urdf.xacro")
    p = tmp_path / "3rps" / "3rps.urdf.xacro"
    p.parent.mkdir()
    p.write_text(text)
    with pytest.raises(us.ModelError, match=r"\$\(find other_robot_pkg\): unknown package"):
        us.load(str(p))


def test_docs_say_that_xacro_can_include_files_and_read_the_environment():
    text = " ".join((Path(__file__).resolve().parents[1] / "docs" / "mechanism-format.md")
                    .read_text(encoding="utf-8").split())
    assert "xacro can include other files and read environment variables" in text
    assert "it includes only files inside those folders" in text
    assert "`$(find pkg)` resolves only to the model's own folder" in text
    from urdfscrew.formats import xacro_rendering
    doc = " ".join(xacro_rendering.__doc__.split())
    assert "xacro reads only files inside those folders" in doc
    assert "Environment variables are read as xacro reads them" in doc


# --------------------------------------------------------------------------------------------
# Bugs found by the corpus in cli.py / sweeps.py, now fixed: regression tests
# --------------------------------------------------------------------------------------------
def test_pairs_pitch_nan_is_a_usage_error(capsys):
    assert main(["pairs", "--pitch", "nan"]) == 2


def test_sweep_with_an_absurd_number_of_steps_is_a_one_line_usage_error():
    res = run_module(["sweep", "3rps", "--from-pose", "0", "0", "0.35", "0", "0", "0",
                      "--to-pose", "0", "0", "0.36", "0", "0", "0", "--steps", str(10 ** 15),
                      "--quiet"])
    assert res.returncode == 2
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr


def test_trajectory_header_with_braces_is_a_one_line_error(tmp_path):
    p = tmp_path / "path.csv"
    p.write_text("t,{x}\n0,1\n1,2\n")
    res = run_module(["sweep", "3rps", "--trajectory", str(p), "--quiet"])
    assert res.returncode == 2
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr


def test_negative_numbers_with_an_exponent_are_accepted(capsys):
    # The planar 3-RPR reaches any nearby planar pose (x, y, yaw); the drawn one is
    # (0.02, 0.01, 0.3) (models/3rpr/README.md). A 3-RPS would not do: with its parasitic
    # motion a general 6-D pose is out of reach.
    assert main(["analyse", "3rpr", "--pose", "0.02", "-1e-3", "0", "0", "0", "3e-1",
                 "--no-finite", "--json"]) == 0
    assert main(["analyse", "3rpr", "--tol", "1e-9", "--pose", "2e-2", "-1.5e-3", "0", "0",
                 "0", "3e-1", "--no-finite"]) == 0


def test_huge_pitch_prints_no_warning():
    res = run_module(["pairs", "--pitch", "1e308"])
    assert res.returncode in (0, 2) and "Warning" not in res.stderr


def test_reference_of_the_rendered_base_is_the_bundled_model():
    assert bi.rendered("3rps") == read_model_text(resolve_model("3rps"))
    assert os.path.isdir(bi.MODELS / "3rps")
