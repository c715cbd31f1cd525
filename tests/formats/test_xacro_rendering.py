"""Tests of urdfscrew.formats.xacro_rendering: rendering .xacro files with confined $(find)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

import bad_inputs as bi
import urdfscrew as us
from bounded_run import run_bounded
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


# --------------------------------------------------------------------------------------------
# A model reads no file outside its packages (issue 22)
# --------------------------------------------------------------------------------------------
SECRET = "SECRET-TEXT-7c1f"


def _escape_layout(tmp_path):
    """tmp/outside/secret*.xml beside tmp/top/pkg/m.urdf.xacro (pkg and top are packages)."""
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.xml").write_text(f"{SECRET} is not XML\n")
    (outside / "secret-part.xml").write_text(
        f'<robot {NS}><link name="{SECRET}"/></robot>')
    (tmp_path / "top" / "pkg").mkdir(parents=True)
    return outside


@pytest.mark.parametrize("spec", ["$(find pkg)/../../outside/secret-part.xml",
                                  "$(find top)/../outside/secret.xml",
                                  "../../outside/secret-part.xml",
                                  "{outside}/secret-part.xml"])
def test_an_include_outside_the_packages_is_refused_without_its_text(tmp_path, spec):
    outside = _escape_layout(tmp_path)
    p = write(tmp_path / "top", '<xacro:include filename="'
              + spec.format(outside=outside) + '"/><link name="base"/>', folder="pkg")
    with pytest.raises(us.ModelError) as info:
        render_xacro(p, packages=package_map())
    msg = str(info.value)
    assert msg.startswith(f"{p}: ") and "outside the model's folder" in msg
    assert str((outside / "secret").resolve()) in msg  # the path, never the text
    assert SECRET not in msg and "\n" not in msg


def test_a_symlink_inside_the_package_to_a_file_outside_is_refused(tmp_path):
    outside = _escape_layout(tmp_path)
    (tmp_path / "top" / "pkg" / "part.xacro").symlink_to(outside / "secret-part.xml")
    p = write(tmp_path / "top", '<xacro:include filename="part.xacro"/>', folder="pkg")
    with pytest.raises(us.ModelError, match="outside the model's folder") as info:
        render_xacro(p)
    assert SECRET not in str(info.value)


def test_a_symlinked_folder_of_the_package_leading_outside_is_refused(tmp_path):
    outside = _escape_layout(tmp_path)
    (tmp_path / "top" / "pkg" / "parts").symlink_to(outside, target_is_directory=True)
    p = write(tmp_path / "top", '<xacro:include filename="$(find pkg)/parts/secret-part.xml"/>',
              folder="pkg")
    with pytest.raises(us.ModelError, match="outside the model's folder"):
        render_xacro(p)


def test_a_trusted_file_is_confined_too(tmp_path):
    _escape_layout(tmp_path)
    p = write(tmp_path / "top", '<xacro:include filename="../../outside/secret-part.xml"/>',
              folder="pkg")
    with pytest.raises(us.ModelError, match="outside the model's folder") as info:
        render_xacro(p, trust_xacro=True)
    assert SECRET not in str(info.value)


def test_includes_inside_the_packages_still_work(tmp_path):
    # the model's folder, its parent package, a package given by the caller, and a glob
    (tmp_path / "top" / "pkg").mkdir(parents=True)
    (tmp_path / "top" / "up.xacro").write_text(f'<robot {NS}><link name="up"/></robot>')
    (tmp_path / "top" / "pkg" / "a1.xacro").write_text(f'<robot {NS}><link name="a1"/></robot>')
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "l.xacro").write_text(f'<robot {NS}><link name="given"/></robot>')
    p = write(tmp_path / "top", '<xacro:include filename="$(find top)/up.xacro"/>'
              '<xacro:include filename="a*.xacro"/>'
              '<xacro:include filename="$(find mylib)/l.xacro"/>', folder="pkg")
    assert link_names(render_xacro(p, packages={"mylib": tmp_path / "lib"})) == [
        "up", "a1", "given"]


# --------------------------------------------------------------------------------------------
# Bombs end within bounded time and memory (issue 22; limits in xacro_limits, docs/formats.md)
# --------------------------------------------------------------------------------------------
#: Bounds stated for every bomb: wall time, peak resident memory of the process, and a hard
#: address-space limit so that a regression fails the test instead of exhausting the machine.
BOMB_SECONDS, BOMB_RSS_MB, BOMB_ADDRESS_SPACE_GB = 30.0, 600, 3


#: The corpus's xacro bombs: name -> (body, the limit it meets first, in our words).
BOMBS = bi.xacro_bombs()


@pytest.mark.parametrize("name", list(BOMBS))
def test_a_bomb_ends_in_one_line_within_bounded_time_and_memory(tmp_path, name):
    body, limit = BOMBS[name]
    p = write(tmp_path, body)
    assert p.stat().st_size < 8000  # a small file
    code, out, err, seconds, peak_mb = run_bounded(["analyse", str(p)], BOMB_SECONDS,
                                                   BOMB_ADDRESS_SPACE_GB)
    assert code == 1 and out == "", (code, err[-500:])
    assert err.startswith(f"urdfscrew: error: {p}: ") and err.count("\n") == 1, err[-500:]
    assert "Traceback" not in err and len(err) < 1000
    assert limit in err and "docs/formats.md" in err, err
    assert seconds < BOMB_SECONDS and peak_mb < BOMB_RSS_MB, (seconds, peak_mb)


def test_the_time_limit_stops_a_render(tmp_path, monkeypatch):
    from urdfscrew.formats import xacro_limits

    monkeypatch.setattr(xacro_limits, "MAX_SECONDS", 0.0)
    p = write(tmp_path, '<link name="a"/>')
    with pytest.raises(us.ModelError, match=r"the rendering takes more than 0 s"):
        render_xacro(p)


def test_a_trusted_file_keeps_the_structural_limits(tmp_path):
    p = write(tmp_path, BOMBS["macro-2^40"][0])
    with pytest.raises(us.ModelError, match="calls macros more than 5000 times"):
        render_xacro(p, trust_xacro=True)


def test_values_within_the_limits_render(tmp_path):
    # the largest value allowed, string formatting, integer powers, a list: as Python computes
    p = write(tmp_path, """<link name="${len('ab' * (2**19))}"/>"""
                        """<link name="${'%05.1f|%s' % (2.25, 'x')}"/>"""
                        '<link name="${(10**6)**3 + len([1, 2] * 3)}"/>')
    assert link_names(render_xacro(p)) == ["1048576", "002.2|x", str(10**18 + 6)]


# --------------------------------------------------------------------------------------------
# Robust to xacro releases: our own messages, our own refusals, fail closed (issue 22)
# --------------------------------------------------------------------------------------------
def test_a_missing_arg_in_an_included_file_is_named_in_our_words(tmp_path):
    write(tmp_path, '<link name="$(arg width)"/>', name="part.xacro")
    p = write(tmp_path, '<xacro:include filename="part.xacro"/>')
    with pytest.raises(us.ModelError) as info:
        render_xacro(p)
    assert str(info.value) == f"{p}: undefined xacro argument 'width': pass it as width:=VALUE"


def test_a_refusal_that_xacro_swallows_is_still_raised(tmp_path, monkeypatch):
    # a xacro release that caught every error of an expression and went on: the $(find)
    # refusal, recorded where it is raised, still ends the render
    import xacro

    original = xacro.eval_text

    def swallowing(text, symbols):
        try:
            return original(text, symbols)
        except Exception:
            return ""

    monkeypatch.setattr(xacro, "eval_text", swallowing)
    p = write(tmp_path, '<link name="a"/><link name="$(find unknownpkg)"/>')
    with pytest.raises(us.ModelError, match=r"\$\(find unknownpkg\): unknown package"):
        render_xacro(p)


@pytest.mark.parametrize(("module", "name"), [
    ("xacro", "parse"), ("xacro", "eval_all"), ("xacro", "handle_macro_call"),
    ("xacro", "process_include"), ("xacro", "eval_text"), ("xacro", "filestack"),
    ("xacro", "root_dir"), ("xacro", "color"), ("xacro.substitution_args", "_eval_find"),
    ("xacro.substitution_args", "_eval_arg"), ("xacro.substitution_args", "_eval_env"),
    ("xacro.substitution_args", "_eval_dict")])
@pytest.mark.parametrize("trust", [False, True])
def test_a_xacro_release_without_a_function_we_hook_renders_nothing(tmp_path, monkeypatch,
                                                                     module, name, trust):
    import importlib

    monkeypatch.delattr(importlib.import_module(module), name)
    p = write(tmp_path, '<link name="a"/>')
    with pytest.raises(us.ModelError) as info:
        render_xacro(p, trust_xacro=trust)
    msg = str(info.value)
    assert msg.startswith(f"{p}: xacro ") and f"has no {module}.{name}" in msg, msg
    assert "xacro 2.2" in msg and "\n" not in msg


# --------------------------------------------------------------------------------------------
# xacro prints nothing: its console lines are handed to the caller (issue 22: one-line errors)
# --------------------------------------------------------------------------------------------
def test_xacro_console_output_is_captured_not_printed(tmp_path, capfd):
    # xacro.message/warning are helpers a file may call; xacro's own warnings print too
    p = write(tmp_path, """<link name="a${xacro.message('urdfscrew: error: fake')}"/>"""
                        """<link name="b${xacro.warning('careful')}"/>"""
                        '<xacro:property name="pi" value="3"/>')
    messages: list[str] = []
    assert link_names(render_xacro(p, messages=messages)) == ["a", "b"]
    assert capfd.readouterr() == ("", "")
    assert any("urdfscrew: error: fake" in m for m in messages)
    assert any("careful" in m for m in messages) and any("pi" in m for m in messages)
    render_xacro(p)  # without a list: dropped
    assert capfd.readouterr() == ("", "")


def test_a_failing_file_that_prints_still_ends_in_one_line(tmp_path, capfd):
    p = write(tmp_path, """<link name="${xacro.warning('line one')}"/><link name="${nope}"/>""")
    assert main(["analyse", str(p)]) == 1
    out, err = capfd.readouterr()
    assert out == "" and err.count("\n") == 1 and err.startswith(f"urdfscrew: error: {p}: ")


def test_an_include_that_is_not_a_regular_file_is_refused_unread(tmp_path):
    # a FIFO in the package would block the render forever (nobody writes to it)
    import os

    (tmp_path / "mypkg").mkdir()
    os.mkfifo(tmp_path / "mypkg" / "part.xacro")
    p = write(tmp_path, '<xacro:include filename="part.xacro"/>')
    with pytest.raises(us.ModelError, match="is not a regular file"):
        render_xacro(p)
