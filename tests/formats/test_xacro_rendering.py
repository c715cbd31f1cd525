"""Tests of urdfscrew.formats.xacro_rendering: rendering .xacro files with confined $(find)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

import urdfscrew as us
from urdfscrew.cli import main
from urdfscrew.formats.models import bundled_models_dir, example_robot_data_robots, package_map
from urdfscrew.formats.xacro_rendering import render_xacro

NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'


def write(tmp_path, body: str, name: str = "m.urdf.xacro", folder: str = "mypkg"):
    d = tmp_path / folder
    d.mkdir(exist_ok=True)
    p = d / name
    p.write_text(f'<?xml version="1.0"?>\n<robot name="r" {NS}>\n{body}\n</robot>\n')
    return p


def link_names(text: str) -> list[str]:
    return [el.get("name") for el in ET.fromstring(text).findall("link")]


def test_properties_args_and_expressions(tmp_path):
    p = write(tmp_path, '<xacro:arg name="w" default="0.5"/>'
                        '<xacro:property name="k" value="3"/>'
                        '<link name="l${k}"/><link name="w$(arg w)"/>'
                        '<link name="e${2*k+1}"/>')
    assert link_names(render_xacro(p)) == ["l3", "w0.5", "e7"]
    assert link_names(render_xacro(p, {"w": 2})) == ["l3", "w2", "e7"]


def test_args_mapping_is_not_modified(tmp_path):
    p = write(tmp_path, '<xacro:arg name="w" default="0.5"/><xacro:arg name="v" default="1"/>'
                        '<link name="w$(arg w)"/>')
    args = {"w": "0.25"}
    render_xacro(p, args)
    assert args == {"w": "0.25"}  # xacro writes defaults into the dict it is given


def test_arguments_do_not_leak_between_renders(tmp_path):
    p = write(tmp_path, '<link name="$(arg foo)"/>')
    assert link_names(render_xacro(p, {"foo": "given"})) == ["given"]
    with pytest.raises(us.ModelError, match="undefined xacro argument 'foo'"):
        render_xacro(p)


def test_relative_include_resolves_from_the_file_not_the_cwd(tmp_path, monkeypatch):
    write(tmp_path, '<link name="included"/>', name="part.xacro")
    p = write(tmp_path, '<xacro:include filename="part.xacro"/><link name="main"/>')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert link_names(render_xacro(p)) == ["included", "main"]


def test_find_own_folder_and_its_parent(tmp_path):
    write(tmp_path, '<link name="from_own"/>', name="part.xacro")
    p = write(tmp_path, '<xacro:include filename="$(find mypkg)/part.xacro"/>'
                        f'<link name="parent_is_$(find {tmp_path.name})"/>')
    names = link_names(render_xacro(p))
    assert names[0] == "from_own"
    assert names[1] == f"parent_is_{tmp_path.resolve()}"


@pytest.mark.parametrize("pkg", ["urdfscrew", "urdfscrew_models"])
def test_find_bundled_models_and_use_their_macros(tmp_path, pkg):
    p = write(tmp_path, f'<xacro:include filename="$(find {pkg})/macros.urdf.xacro"/>'
                        '<xacro:body name="made_by_macro"/>'
                        '<link name="dir_$(find 3rps)"/>')
    names = link_names(render_xacro(p, packages=package_map()))
    assert names == ["made_by_macro", f"dir_{bundled_models_dir() / '3rps'}"]


@pytest.mark.skipif(example_robot_data_robots() is None, reason="example-robot-data missing")
@pytest.mark.parametrize("pkg", ["example-robot-data", "example_robot_data"])
def test_find_example_robot_data(tmp_path, pkg):
    p = write(tmp_path, f'<link name="at_$(find {pkg})"/><link name="ur_$(find ur_description)"/>')
    robots = example_robot_data_robots()
    names = link_names(render_xacro(p, packages=package_map()))
    assert names == [f"at_{robots}", f"ur_{robots / 'ur_description'}"]


def test_find_unknown_package_refused(tmp_path):
    p = write(tmp_path, '<link name="$(find unknownpkg)"/>')
    with pytest.raises(us.ModelError) as info:
        render_xacro(p, packages=package_map())
    msg = str(info.value)
    assert msg.startswith(f"{p}: $(find unknownpkg): unknown package 'unknownpkg'")
    assert "urdfscrew resolves only" in msg and "urdfscrew_models" in msg and "mypkg" in msg
    assert msg.count("unknown package") == 1  # one clean message, not xacro's wrapping


def test_find_is_restored_after_rendering(tmp_path):
    # Our $(find) is in force only while we render: xacro called directly afterwards does not
    # consult our package map (whatever xacro itself then does with an unknown package).
    import xacro

    p = write(tmp_path, '<link name="$(find unknownpkg)"/>')
    with pytest.raises(us.ModelError):
        render_xacro(p)
    try:
        xacro.process_file(str(p))
    except Exception as exc:  # xacro's own failure, in its own words: not ours
        assert not isinstance(exc, us.ModelError)
        assert "urdfscrew resolves only" not in str(exc)
    ok = write(tmp_path, '<link name="$(find mypkg)"/>', name="ok.xacro")
    assert link_names(render_xacro(ok)) == [str((tmp_path / "mypkg").resolve())]


def xacro_error(path, render) -> str:
    """The one-line ModelError of ``render()``, checked to carry our prefix for ``path``.

    What follows the prefix is xacro's (or expat's, or Python's) text: tests look in it only
    for the name the file itself wrote (a property, a macro, an included file).
    """
    with pytest.raises(us.ModelError) as info:
        render()
    msg = str(info.value)
    assert msg.startswith(f"{path}: xacro error: ") and "\n" not in msg, msg
    return msg[len(f"{path}: xacro error: "):]


def test_syntax_error(tmp_path):
    p = write(tmp_path, '<link name="a">')
    assert xacro_error(p, lambda: render_xacro(p))


def test_undefined_property(tmp_path):
    p = write(tmp_path, '<link name="${nope}"/>')
    assert "nope" in xacro_error(p, lambda: render_xacro(p))


def test_missing_arg(tmp_path):
    p = write(tmp_path, '<link name="$(arg width)"/>')
    with pytest.raises(us.ModelError,
                       match="undefined xacro argument 'width': pass it as width:=VALUE"):
        render_xacro(p)


def test_unknown_macro(tmp_path):
    p = write(tmp_path, '<xacro:nomacro name="x"/>')
    assert "nomacro" in xacro_error(p, lambda: render_xacro(p))


def test_missing_include(tmp_path):
    p = write(tmp_path, '<xacro:include filename="missing.xacro"/>')
    assert "missing.xacro" in xacro_error(p, lambda: render_xacro(p))


def test_messages_are_one_line(tmp_path):
    p = write(tmp_path, '<link name="${1 +}"/>')
    assert xacro_error(p, lambda: render_xacro(p))  # xacro_error checks: one line


# --------------------------------------------------------------------------------------------
# A model file runs no code unless the user trusts it
# --------------------------------------------------------------------------------------------
def _hostile_model(tmp_path):
    """A two-link xacro whose link name, as xacro 2.2 evaluates it, writes a marker file.

    The generator expression has no ``__`` name (xacro filters those only in the outer
    expression): the generator's own frame leads back to the builtins, and so to ``open``.
    """
    marker = tmp_path / "marker"
    payload = ("${list((g := (g.gi_frame.f_back.f_back.f_builtins['open']('" + str(marker)
               + "', 'w').write('x') for _ in [1])))}")
    path = tmp_path / "hostile.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<link name="base"/><link name="tip"/>'
                    f'<joint name="J{payload}" type="revolute"><parent link="base"/>'
                    '<child link="tip"/><axis xyz="0 0 1"/>'
                    '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    return path, marker


def test_a_hostile_expression_is_refused_and_never_runs(tmp_path):
    path, marker = _hostile_model(tmp_path)
    with pytest.raises(us.ModelError) as info:
        us.load(str(path))
    assert not marker.exists()
    msg = str(info.value)
    assert msg.startswith(f"{path}: xacro expression '")
    assert "--trust-xacro" in msg and "trust_xacro=True" in msg and "\n" not in msg


def test_the_cli_refuses_it_in_one_line_and_names_the_option(tmp_path, capsys):
    path, marker = _hostile_model(tmp_path)
    for argv in (["analyse", str(path)], ["sweep", str(path), "--from-actuators", "0",
                                          "--to-actuators", "1"],
                 ["map", str(path), "--over", "q", "--axis", "q0=0:1:2"],
                 ["convert", str(path), str(tmp_path / "out.urdf")]):
        assert main(argv) == 1, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "--trust-xacro" in err, argv
        assert not marker.exists(), argv


def test_trust_xacro_renders_a_file_as_xacro_does(tmp_path):
    """The same file, trusted, runs its expression (here: writes the marker) and loads."""
    path, marker = _hostile_model(tmp_path)
    mech = us.load(str(path), trust_xacro=True)
    assert marker.exists()
    assert mech.joint_names[0].startswith("J")
