"""What the subcommands share (urdfscrew.cli.common): no output may overwrite an input.

Issue 22: ``convert m.urdf m.urdf`` overwrote its input (visuals and comments lost) and
``sweep --trajectory T.csv --csv T.csv`` its trajectory. Every case is refused as a usage error
(exit 2, one line) before any work, also when the output reaches the input through a symbolic
or a hard link; the input is left byte for byte as it was.
"""

from __future__ import annotations

import os

import pytest

import reader_fixtures as fx
from urdfscrew.cli.main import main
from urdfscrew.formats.models import read_model_text, resolve_model

PREFIX = "urdfscrew: error: "
POSE_PATH = ("--from-pose", "0", "0", "0.35", "0", "0", "0", "--to-pose", "0", "0", "0.36", "0",
             "0", "0", "--steps", "1", "--quiet")
TRAJECTORY = "t,x,y,z,roll,pitch,yaw\n0,0,0,0.35,0,0,0\n1,0,0,0.36,0,0,0\n"


def refused(capsys, argv: list[str], *words: str) -> str:
    rc = main(argv)
    out, err = capsys.readouterr()
    assert rc == 2, err
    assert out == ""
    assert len(err.splitlines()) == 1 and err.startswith(PREFIX), err
    for w in words:
        assert w in err, (w, err)
    return err


@pytest.fixture
def model(tmp_path):
    """A plain URDF of the 3-RPS with a comment (what convert would drop)."""
    text = read_model_text(resolve_model("3rps")).replace(
        "</robot>", "<!-- keep me --></robot>")
    path = tmp_path / "m.urdf"
    path.write_text(text)
    return path


def link(kind: str, target, at):
    if kind == "symlink":
        os.symlink(target, at)
    elif kind == "hardlink":
        os.link(target, at)
    return at


@pytest.mark.parametrize("kind", ["same", "symlink", "hardlink"])
def test_convert_onto_its_model_is_refused(capsys, model, tmp_path, kind):
    before = model.read_bytes()
    out = model if kind == "same" else link(kind, model, tmp_path / "out.urdf")
    refused(capsys, ["convert", str(model), str(out)], str(out), "is the model file",
            "choose another output")
    assert model.read_bytes() == before


@pytest.mark.parametrize("kind", ["same", "symlink", "hardlink"])
def test_sweep_onto_its_trajectory_is_refused(capsys, tmp_path, kind):
    traj = tmp_path / "T.csv"
    traj.write_text(TRAJECTORY)
    out = traj if kind == "same" else link(kind, traj, tmp_path / "series.csv")
    refused(capsys, ["sweep", "3rps", "--trajectory", str(traj), "--csv", str(out), "--quiet"],
            f"--csv {out} is the trajectory")
    assert traj.read_text() == TRAJECTORY


def test_the_closure_yaml_is_an_input_too(capsys, tmp_path):
    files = fx.epr_files(fx.five_bar())
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    urdf, yaml = tmp_path / "robot.urdf", tmp_path / "robot.yaml"
    # Found beside the model ...
    refused(capsys, ["sweep", str(urdf), *POSE_PATH, "--csv", str(yaml)],
            "is the closure file beside the model")
    # ... or given with --loops.
    other = tmp_path / "loops.yaml"
    other.write_text(files["robot.yaml"])
    store = link("symlink", other, tmp_path / "m.npz")
    refused(capsys, ["map", str(urdf), "--loops", str(other), "--over", "q", "--axis",
                     "q0=0:0.1:2", "--out", str(store)], "is the --loops file")
    assert yaml.read_text() == files["robot.yaml"] and other.read_text() == files["robot.yaml"]


def test_every_writing_command_checks(capsys, model, tmp_path):
    # draw, view and map write files too: an output that is the model is refused alike.
    png = link("symlink", model, tmp_path / "fig.png")
    refused(capsys, ["draw", str(model), "--out", str(png)], "is the model file")
    html = link("symlink", model, tmp_path / "view.html")
    refused(capsys, ["view", str(model), "--html", str(html)], "is the model file")
    npz = link("hardlink", model, tmp_path / "m.npz")
    refused(capsys, ["map", str(model), "--over", "actuators", "--axis", "P1=0:0.01:2",
                     "--out", str(npz)], f"--out {npz} is the model file")
    # A bundled model's own file is an input as well.
    bundled = str(resolve_model("3rps").path)
    before = resolve_model("3rps").path.read_bytes()
    refused(capsys, ["sweep", "3rps", *POSE_PATH, "--csv", bundled], "is the model file")
    assert resolve_model("3rps").path.read_bytes() == before


def test_two_outputs_on_one_file_are_refused(capsys, tmp_path):
    refused(capsys, ["sweep", "3rps", *POSE_PATH, "--csv", str(tmp_path / "a.png"), "--plot",
                     str(tmp_path / "a.png")], "--csv and --plot name the same file")


def test_distinct_outputs_run(capsys, model, tmp_path):
    out = tmp_path / "copy.urdf"
    assert main(["convert", str(model), str(out)]) == 0
    capsys.readouterr()
    assert out.is_file() and "keep me" in model.read_text()


# ------------------------------------------------------------------------------------------
# Outputs that cannot be written are refused before any work (check_output_path)
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("argv", "shown"), [
    (["sweep", "3rps", *POSE_PATH, "--csv", "{dir}"], "{dir}: cannot write the CSV: it is a"
     " folder; give a file name"),
    (["sweep", "3rps", *POSE_PATH, "--csv", "{dir}/no/s.csv"], "{dir}/no/s.csv: cannot write"
     " the CSV: the folder '{dir}/no' does not exist"),
    (["sweep", "3rps", *POSE_PATH, "--plot", "{dir}/afile/p.png"], "{dir}/afile/p.png: cannot"
     " write the figure: '{dir}/afile' is not a folder"),
    (["map", "3rps", "--over", "actuators", "--axis", "P1=-0.1:0:2", "--out", "{dir}/m.npz"],
     "{dir}/m.npz: cannot write the map: it is a folder; give a file name"),
    (["draw", "3rps", "--out", "{dir}/d.png"], "{dir}/d.png: cannot write the figure: it is a"
     " folder; give a file name"),
    (["convert", "3rps", "{dir}/c.urdf"], "{dir}/c.urdf: cannot write the file: it is a"
     " folder; give a file name"),
    (["view", "3rps", "--html", "{dir}/no/v.html"], "{dir}/no/v.html: cannot write the view:"
     " the folder '{dir}/no' does not exist"),
])
def test_an_output_that_cannot_be_written_is_refused_before_the_model_is_read(
        tmp_path, capsys, monkeypatch, argv, shown):
    # Issue 22: `map --out DIR.npz` onto a folder failed with a traceback after the whole map.
    # The model is never loaded (the loader would fail the test).
    import urdfscrew.mechanism.loading as loading

    for folder in ("m.npz", "d.png", "c.urdf"):
        (tmp_path / folder).mkdir()
    (tmp_path / "afile").write_text("a file, not a folder")

    def no_load(*args, **kwargs):
        raise AssertionError("the model was loaded before the outputs were checked")

    monkeypatch.setattr(loading, "load", no_load)
    d = str(tmp_path)
    line = refused(capsys, [a.replace("{dir}", d) for a in argv]).rstrip("\n")
    assert line == PREFIX + shown.replace("{dir}", d)


def test_a_zarr_store_may_be_an_existing_folder_and_devices_are_accepted(tmp_path):
    from urdfscrew.cli.common import check_output_path

    (tmp_path / "m.zarr").mkdir()
    check_output_path(str(tmp_path / "m.zarr"), "--out")
    check_output_path(str(tmp_path / "new.csv"), "--csv")
    check_output_path("/dev/null", "--csv")


def test_an_existing_writable_output_needs_no_writable_folder(tmp_path, monkeypatch):
    # A user who may not create files in /dev still writes to /dev/null or /dev/stdout (as a
    # user who is not root: os.access says no for every path but /dev/null here).
    import urdfscrew.cli.common as common

    monkeypatch.setattr(common.os, "access", lambda path, mode: path == "/dev/null")
    common.check_output_path("/dev/null", "--csv")
    with pytest.raises(common.UsageError) as info:
        common.check_output_path(str(tmp_path / "new.csv"), "--csv")
    assert str(info.value) == (f"{tmp_path / 'new.csv'}: cannot write the CSV: no permission to"
                               f" write in the folder '{tmp_path}'")
    (tmp_path / "old.csv").write_text("")
    with pytest.raises(common.UsageError, match="old.csv: cannot write the CSV: no permission"
                                                " to write it"):
        common.check_output_path(str(tmp_path / "old.csv"), "--csv")


def test_words_left_over_point_to_the_subcommands_help(capsys):
    from urdfscrew.cli.main import main

    assert main(["analyse", "3rps", "--bogus"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith("(see 'urdfscrew analyse --help')") and "--bogus" in err


def test_a_pose_list_that_swallowed_a_positional_word_names_it(capsys, tmp_path):
    from urdfscrew.cli.main import main

    out = str(tmp_path / "o.urdf")
    assert main(["convert", "3rps", "--pose", "z=0.3", "roll=0.1", out]) == 2
    err = capsys.readouterr().err
    assert f"'{out}' is neither a number nor NAME=VALUE" in err and "positional" in err


def test_a_sweep_of_actuators_on_a_model_without_any_says_how_to_choose_them(capsys, tmp_path):
    # A two-joint serial arm declares no actuators: the actuator path cannot be read.
    from urdf_builders import joint, link, robot
    from urdfscrew.cli.main import main

    path = tmp_path / "arm.urdf"
    path.write_text(robot(link("base"), link("a"), link("b"),
                          joint("q1", "revolute", "base", "a", axis="0 0 1"),
                          joint("q2", "revolute", "a", "b", xyz="0.3 0 0", axis="0 0 1")))
    assert main(["sweep", str(path), "--from-actuators", "0", "--to-actuators", "1"]) == 2
    err = capsys.readouterr().err
    assert "declares no actuators: choose them with --actuators" in err and "q1, q2" in err
