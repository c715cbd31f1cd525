"""Tests of urdfscrew.formats.models: bundled models, example-robot-data robots, user files."""

from __future__ import annotations

import importlib.metadata
import os
import re
import resource
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdf_builders import rpy_matrix
from urdfscrew.formats.models import (
    MAX_FILE_BYTES,
    SERIAL_ROBOTS,
    bundled_model_names,
    bundled_models_dir,
    example_robot_data_robots,
    input_file_problem,
    model_names,
    read_input_bytes,
    read_model_text,
    resolve_model,
)

#: The table of models/README.md.
README_MODELS = ["3prrr", "3prs", "3rpr", "3rps", "3rrr", "3upu", "6ups", "agileeye", "fivebar",
                 "fourbar", "parallelogram", "rdelta"]
HAVE_ERD = example_robot_data_robots() is not None
needs_erd = pytest.mark.skipif(not HAVE_ERD, reason="example-robot-data is not installed")


def test_bundled_model_names_are_the_readme_table():
    assert bundled_model_names() == README_MODELS


def test_bundled_models_dir_holds_the_macros_and_the_models():
    root = bundled_models_dir()
    assert (root / "macros.urdf.xacro").is_file()
    for name in README_MODELS:
        assert (root / name / f"{name}.urdf.xacro").is_file()
        assert (root / name / "README.md").is_file()


def test_installed_example_robot_data_is_found():
    # The canary of every needs_erd test: they skip when example_robot_data_robots() is None.
    # If the distribution is installed but a release moved its files (or renamed it) so that
    # its robots folder is no longer found, this fails instead of ~20 tests skipping quietly.
    installed = {re.sub(r"[-_.]+", "-", d.metadata["Name"] or "").lower()
                 for d in importlib.metadata.distributions()}
    if "example-robot-data" not in installed:
        pytest.skip("example-robot-data is not installed")
    robots = example_robot_data_robots()
    assert robots is not None and robots.is_dir()
    for r in SERIAL_ROBOTS.values():
        assert (robots / r.path).is_file(), r.path


@needs_erd
def test_model_names_lists_bundled_and_serial_robots():
    names = model_names()
    for name in README_MODELS:
        assert names[name] == "bundled"
    for name in ("ur3", "ur5", "ur10", "panda"):
        assert names[name].startswith("example-robot-data (")
        assert SERIAL_ROBOTS[name].platform in names[name]


@needs_erd
def test_serial_robot_files_exist():
    robots = example_robot_data_robots()
    for r in SERIAL_ROBOTS.values():
        assert (robots / r.path).is_file(), r.path


def test_resolve_bundled_name():
    src = resolve_model("3rps")
    assert src.is_xacro and src.platform is None
    assert src.path == bundled_models_dir() / "3rps" / "3rps.urdf.xacro"


@needs_erd
def test_resolve_serial_robot():
    src = resolve_model("ur5")
    assert not src.is_xacro
    assert src.platform == "tool0"
    assert src.path.name == "ur5_robot.urdf" and src.path.is_file()


def test_resolve_paths(tmp_path):
    urdf = tmp_path / "a.urdf"
    urdf.write_text('<robot name="r"><link name="a"/></robot>')
    xac = tmp_path / "b.urdf.xacro"
    xac.write_text('<robot name="r"><link name="a"/></robot>')
    assert resolve_model(str(urdf)).is_xacro is False
    assert resolve_model(str(xac)).is_xacro is True
    assert resolve_model(str(xac)).path == Path(xac)


def test_resolve_empty_name():
    with pytest.raises(us.ModelError, match="empty model name"):
        resolve_model("")


def test_resolve_unknown_name_lists_the_known_ones():
    with pytest.raises(us.ModelError, match=r"nosuchmodel: unknown model; expected a file path,"
                                            r" a bundled model \(3prrr, (3prs, )?3rpr, 3rps, 3rrr"):
        resolve_model("nosuchmodel")


@needs_erd
def test_resolve_unknown_name_counts_the_robots_and_suggests_a_close_one():
    with pytest.raises(us.ModelError) as err:
        resolve_model("talosx")
    message = str(err.value)
    assert "example-robot-data's" in message and "'urdfscrew models'" in message
    assert message.endswith("did you mean 'talos'?")


def test_resolve_missing_file(tmp_path):
    p = tmp_path / "missing.urdf"
    with pytest.raises(us.ModelError, match="missing.urdf: no such file"):
        resolve_model(str(p))


def test_resolve_directory(tmp_path):
    with pytest.raises(us.ModelError, match="is a directory; expected a .urdf"):
        resolve_model(str(tmp_path))


def test_read_plain_urdf_with_args_refused(tmp_path):
    p = tmp_path / "a.urdf"
    p.write_text('<robot name="r"><link name="a"/></robot>')
    with pytest.raises(us.UsageError, match="args were given but the model is not a .xacro"):
        read_model_text(resolve_model(str(p)), {"h": "1"})


def test_read_non_utf8_file(tmp_path):
    p = tmp_path / "garbage.urdf"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\xfd\x00")
    with pytest.raises(us.ModelError, match="garbage.urdf: not a text file"):
        read_model_text(resolve_model(str(p)))


def test_read_xacro_with_args():
    text = read_model_text(resolve_model("3rps"), {"h": "0.5"})
    root = ET.fromstring(text)
    mount = [j for j in root.findall("joint") if j.get("name") == "platform_mount"]
    assert mount  # the model is rendered...
    # ... with h = 0.5: at q = 0 the platform is at (0, 0, h) (models/3rps/README.md).
    model = pin.buildModelFromXML(text)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    p = data.oMf[model.getFrameId("platform")].translation
    np.testing.assert_allclose(p, [0, 0, 0.5], atol=1e-12)


def _origin(el):
    xyz = [float(v) for v in (el.get("xyz") or "0 0 0").split()]
    rpy = [float(v) for v in (el.get("rpy") or "0 0 0").split()]
    return pin.SE3(rpy_matrix(*rpy), np.array(xyz))


VARIANTS = {
    "3rps": {"rb": "0.25", "rp": "0.1", "h": "0.5", "actuation": "R"},
    "3upu": {"rb": "0.2", "rp": "0.35", "h": "0.25"},
    "rdelta": {"rb": "0.15", "rp": "0.05", "la": "0.25", "lf": "0.5", "e": "0.1",
               "alpha": "0.2"},
    "3rrr": {"x": "-0.03", "y": "0.04", "phi": "-0.2", "elbow": "-1"},
    "3rpr": {"x": "0.05", "y": "-0.02", "phi": "0.6", "actuation": "P"},
    "6ups": {"rb": "0.4", "rp": "0.25", "h": "0.5", "db": "0.3", "dp": "0.15", "yaw": "0.1"},
    "fourbar": {"ground": "0.5", "crank": "0.1", "coupler": "0.45", "rocker": "0.3",
                "theta": "2.0"},
    "parallelogram": {"ground": "0.3", "crank": "0.2", "theta": "0.7"},
    "3prrr": {"l1": "0.2", "l2": "0.25", "r": "0.05"},
    "agileeye": {"r": "0.25"},
    "3prs": {"rb": "0.25", "rp": "0.1", "h": "0.3"},
    "fivebar": {"base": "0.3", "l1": "0.25", "l2": "0.3", "x": "-0.04", "y": "0.35",
                "elbow1": "-1", "elbow2": "1"},
}


@pytest.mark.parametrize("name", README_MODELS)
@pytest.mark.parametrize("variant", ["defaults", "variant"])
def test_bundled_loop_frames_coincide_exactly_at_q0(name, variant):
    """models/README.md: at pinocchio.neutral both frames of every loop joint coincide."""
    args = {} if variant == "defaults" else VARIANTS[name]
    text = read_model_text(resolve_model(name), args)
    root = ET.fromstring(text)
    model = pin.buildModelFromXML(text)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    loops = root.findall("loop_joint")
    assert loops
    for lj in loops:
        frames = []
        for tag in ("link1", "link2"):
            el = lj.find(tag)
            frames.append(data.oMf[model.getFrameId(el.get("link"))] * _origin(el))
        rel = frames[0].inverse() * frames[1]
        np.testing.assert_allclose(rel.translation, 0, atol=1e-9, err_msg=lj.get("name"))
        np.testing.assert_allclose(rel.rotation, np.eye(3), atol=1e-9, err_msg=lj.get("name"))


# --------------------------------------------------------------------------------------------
# Only regular files of at most MAX_FILE_BYTES are read (issue 22: /dev/zero was read forever)
# --------------------------------------------------------------------------------------------
def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (4 * 2**30, 4 * 2**30))


def _run(argv: list[str], timeout: float = 60) -> subprocess.CompletedProcess:
    # In a subprocess with a timeout and 4 GB of address space: without the check, the read
    # never ends (and /dev/zero filled the memory).
    return subprocess.run([sys.executable, *argv], capture_output=True, text=True,
                          timeout=timeout, preexec_fn=_limit_memory)


@pytest.mark.parametrize("make", ["device", "fifo"])
def test_a_device_or_a_pipe_is_refused_in_one_line(tmp_path, make):
    # /dev/zero grew the process by 10 GB in 20 s; a FIFO without a writer blocks forever.
    # Bounds: 60 s and 4 GB (the refusal reads nothing).
    if make == "device":
        path = "/dev/zero"
    else:
        path = str(tmp_path / "model.urdf")
        os.mkfifo(path)
    res = _run(["-m", "urdfscrew", "analyse", path])
    assert res.returncode == 1, res.stderr
    assert res.stderr.splitlines() == [
        f"urdfscrew: error: {path}: is {'a device' if make == 'device' else 'a pipe'}, not a"
        " regular file; expected a .urdf, .urdf.xacro, SDF .sdf or MJCF .xml file"]
    lib = _run(["-c", "import urdfscrew as us\ntry:\n    us.load(" + repr(path) + ")\n"
                "except us.ModelError as exc:\n    print(type(exc).__name__, exc.source)"])
    assert lib.stdout.split() == ["ModelError", path], lib.stderr


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path):
    # A sparse file one byte over the limit: refused from its size, nothing read.
    p = tmp_path / "huge.urdf"
    with open(p, "wb") as fh:
        fh.truncate(MAX_FILE_BYTES + 1)
    with pytest.raises(us.ModelError) as info:
        us.load(str(p))
    assert str(info.value) == (f"{p}: is {MAX_FILE_BYTES + 1:,} bytes; files of at most"
                               f" {MAX_FILE_BYTES:,} bytes (64 MB) are read")
    x = tmp_path / "huge.urdf.xacro"  # a xacro file too, before xacro reads it
    os.link(p, x)
    with pytest.raises(us.ModelError, match="files of at most"):
        us.load(str(x))


def test_input_file_problem_accepts_a_regular_file_and_says_why_not_otherwise(tmp_path):
    ok = tmp_path / "m.urdf"
    ok.write_text("<robot/>")
    assert input_file_problem(ok, "a URDF file") is None
    assert input_file_problem(tmp_path / "missing.urdf", "a URDF file") is None  # reader's
    assert input_file_problem("/dev/null", "a URDF file") == (
        "is a device, not a regular file; expected a URDF file")
    assert input_file_problem(tmp_path, "a URDF file") == (
        "is a directory, not a regular file; expected a URDF file")
    assert read_input_bytes(ok) == b"<robot/>"


def test_a_trajectory_device_is_refused_in_one_line():
    res = _run(["-m", "urdfscrew", "sweep", "3rps", "--trajectory", "/dev/zero", "--quiet"])
    assert res.returncode == 2, res.stderr
    assert res.stderr.splitlines() == [
        "urdfscrew: error: /dev/zero: the trajectory is a device, not a regular file;"
        " expected a CSV file"]
