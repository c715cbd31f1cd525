"""``$(find pkg)`` through ROS_PACKAGE_PATH, AMENT_PREFIX_PATH and ``--package NAME=DIR``.

Each test builds a small workspace in a temporary folder: a model outside it that includes a
part from a package, the package found as ROS 1 finds it (a ``package.xml`` whose ``<name>``
is the package, searched below the ``ROS_PACKAGE_PATH`` folders) or as ROS 2 installs it
(``<prefix>/share/<pkg>``). What is expected is where the package folder was put.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.errors import ModelError, UsageError
from urdfscrew.formats.ros_packages import PackageSearch

XACRO = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
PREFIX = "urdfscrew: error: "
#: A one-joint robot that the model includes from a package: links base, tip; joint j.
PART = (f'<robot {XACRO}><link name="base"/><link name="tip"/><joint name="j" type="revolute">'
        '<parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')


@pytest.fixture(autouse=True)
def no_ros_environment(monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)


def package(folder: Path, name: str | None, manifest: str = "package.xml") -> Path:
    """A package folder holding ``part.xacro`` (and a manifest naming it ``name``)."""
    folder.mkdir(parents=True)
    if name is not None:
        (folder / manifest).write_text(f"<package format='3'><name>{name}</name></package>")
    (folder / "part.xacro").write_text(PART)
    return folder


def model(tmp_path: Path, pkg: str, extra: str = "") -> str:
    path = tmp_path / "home" / "user" / "robot.urdf.xacro"  # readable: home/ and below
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f'<robot {XACRO} name="r"><xacro:include filename="$(find {pkg})/'
                    f'part.xacro"/>{extra}<link name="at_$(find {pkg})"/>'
                    '<joint name="fix" type="fixed"><parent link="tip"/><child link='
                    f'"at_$(find {pkg})"/></joint></robot>')
    return str(path)


def found_at(mech) -> str:
    """Where ``$(find pkg)`` resolved: the name of the link written ``at_$(find pkg)``."""
    return next(f.name for f in mech.model.frames if f.name.startswith("at_"))[3:]


def test_ros_package_path_finds_a_package_by_its_manifest_name(tmp_path, monkeypatch):
    ws = tmp_path / "ws" / "src"
    pkg = package(ws / "deep" / "folder_not_named_so", "my_parts")
    monkeypatch.setenv("ROS_PACKAGE_PATH", f"{tmp_path / 'empty_entry'}:{ws}")
    mech = us.load(model(tmp_path, "my_parts"))
    assert found_at(mech) == str(pkg)
    assert "j" in mech.joint_names          # the part was included from the package


def test_ros_package_path_finds_a_folder_named_so_and_skips_ignored_and_nested(
        tmp_path, monkeypatch):
    ws = tmp_path / "ws"
    ignored = package(ws / "a_ignored" / "my_parts", None, "manifest.xml")
    (ignored.parent / "CATKIN_IGNORE").write_text("")
    (ignored / "manifest.xml").write_text("<package/>")
    outer = package(ws / "b_outer", "outer")         # a package: not searched below
    package(outer / "my_parts", "my_parts")
    legacy = package(ws / "c" / "my_parts", None, "manifest.xml")
    (legacy / "manifest.xml").write_text("<package/>")   # rosbuild: named by its folder
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(ws))
    assert found_at(us.load(model(tmp_path, "my_parts"))) == str(legacy)


def test_ament_prefix_path_finds_share_pkg(tmp_path, monkeypatch):
    share = package(tmp_path / "install" / "share" / "my_parts", "my_parts")
    monkeypatch.setenv("AMENT_PREFIX_PATH", f"{tmp_path / 'other'}:{tmp_path / 'install'}")
    assert found_at(us.load(model(tmp_path, "my_parts"))) == str(share)


def test_ros_package_path_comes_before_ament_and_packages_before_both(tmp_path, monkeypatch):
    ros = package(tmp_path / "ws" / "p", "my_parts")
    package(tmp_path / "install" / "share" / "my_parts", "my_parts")
    mine = package(tmp_path / "mine", None)
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path / "install"))
    path = model(tmp_path, "my_parts")
    assert found_at(us.load(path)) == str(ros)
    assert found_at(us.load(path, packages={"my_parts": mine})) == str(mine)


def test_cli_package_option_maps_one_package(tmp_path, capsys):
    mine = package(tmp_path / "mine", None)
    path = model(tmp_path, "my_parts")
    assert main(["convert", path, str(tmp_path / "out.urdf"), "--package",
                 f"my_parts={mine}", "--package", f"unused={tmp_path}"]) == 0
    assert f'name="at_{mine}"' in (tmp_path / "out.urdf").read_text()


def test_an_include_outside_the_package_found_is_refused(tmp_path, monkeypatch):
    # The workspace holds the package and, beside it, a file the model reaches for through
    # the package folder: only the package's own folder is readable.
    ws = tmp_path / "ws"
    package(ws / "my_parts", "my_parts")
    (ws / "other").mkdir()
    (ws / "other" / "secret.xacro").write_text(PART)
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(ws))
    path = model(tmp_path, "my_parts",
                 '<xacro:include filename="$(find my_parts)/../other/secret.xacro"/>')
    with pytest.raises(ModelError) as err:
        us.load(path)
    msg = str(err.value)
    assert msg.startswith(path) and "outside the model's folder" in msg and "\n" not in msg


def test_unknown_package_names_where_it_was_looked_for(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path))
    path = model(tmp_path, "nowhere_pkg")
    assert main(["analyse", path]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{PREFIX}{path}: $(find nowhere_pkg): unknown package") and \
        len(err.splitlines()) == 1
    assert "--package NAME=DIR" in err and "ROS_PACKAGE_PATH searched" in err


@pytest.mark.parametrize(("option", "named"), [("mypkg", "--package 'mypkg'"),
                                               ("=dir", "--package '=dir'"),
                                               ("mypkg=", "--package 'mypkg='")])
def test_package_option_without_name_and_folder_is_a_usage_error(option, named, capsys):
    assert main(["analyse", "3rps", "--package", option]) == 2
    err = capsys.readouterr().err
    assert err.startswith(PREFIX) and named in err and "NAME=DIR" in err
    assert len(err.splitlines()) == 1


def test_package_folder_must_exist(tmp_path, capsys):
    missing = tmp_path / "no_such_folder"
    with pytest.raises(UsageError, match="does not exist"):
        us.load("3rps", packages={"mypkg": missing})
    afile = tmp_path / "afile"
    afile.write_text("")
    with pytest.raises(UsageError, match="is not a folder"):
        us.load("3rps", packages={"mypkg": afile})
    with pytest.raises(UsageError, match="not a package name"):
        us.load("3rps", packages={"..": tmp_path})
    assert main(["analyse", "3rps", "--package", f"mypkg={missing}"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(PREFIX) and str(missing) in err and len(err.splitlines()) == 1


def test_search_is_bounded_and_names_only_packages(tmp_path):
    search = PackageSearch.from_environment(environ={"ROS_PACKAGE_PATH": str(tmp_path),
                                                     "AMENT_PREFIX_PATH": str(tmp_path)})
    (tmp_path / "share").mkdir()
    (tmp_path / "loop").symlink_to(tmp_path)          # a link back up: searched once
    assert search.find_in_environment("..") is None   # not a package name
    assert search.find_in_environment("nothing") is None
