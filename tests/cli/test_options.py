"""One set of options, the same everywhere (issue 27 §1, issue 25 §5): urdfscrew.cli.conventions.

Shared reader and configuration options on every command that reads a model, global options
before or after the subcommand, one convention per option with the old spellings kept (and
noted), shell completion, MODEL '-' on the standard input, exit 3 for a missing extra checked
before any work.
"""

import json
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import urdfscrew
from urdfscrew.cli.main import get_argument_parser, main

ROOT = Path(__file__).resolve().parents[2]
PREFIX = "urdfscrew: error: "

#: Every command that reads a model, with the arguments it needs besides the shared options
#: ("{dir}" is a temporary folder).
COMMANDS = {
    "analyse": ["--no-finite"],
    "sweep": ["--from-actuators", "0", "0", "0", "--to-actuators", "0.01", "0", "0",
              "--steps", "2"],
    "map": ["--over", "actuators", "--axis", "P1=0:0.01:2"],
    "draw": ["--plot", "{dir}/f.png"],
    "view": ["--html", "{dir}/v.html"],
    "convert": ["{dir}/out.urdf"],
}
#: The shared options (issue 27 §1: the reader options and the configuration options).
READER = ["--arg", "--trust-xacro", "--platform", "--no-platform", "--base", "--loops",
          "--closing", "--package"]
CONFIGURATION = ["--q", "--actuator-values", "--pose", "--actuators", "--tol"]
GLOBAL = ["--debug", "--quiet", "--version"]


def subparsers():
    parser = get_argument_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return parser, sub.choices


def option_strings(p) -> set[str]:
    return {s for a in p._actions for s in a.option_strings if a.help != "==SUPPRESS=="}


def argv(cmd: str, tmp_path, *extra: str, model: str = "3rps") -> list[str]:
    rest = [a.replace("{dir}", str(tmp_path)) for a in COMMANDS[cmd]]
    if cmd == "convert":  # its positional output after the model
        return [cmd, model, *rest, *extra]
    return [cmd, model, *rest, *extra]


def one_error_line(capsys) -> str:
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(PREFIX), err
    return lines[0]


# -- the shared options ------------------------------------------------------------------------
@pytest.mark.parametrize("cmd", COMMANDS)
def test_every_command_that_reads_a_model_has_the_same_shared_options(cmd):
    _, parsers = subparsers()
    mine = option_strings(parsers[cmd])
    for opt in READER + CONFIGURATION + GLOBAL:
        assert opt in mine, f"{cmd} lacks {opt}"
    # one definition: whatever the reader and configuration options of analyse are, every
    # command has them (an option added to the shared set reaches all of them)
    shared = {a.dest for g in parsers["analyse"]._action_groups if g.title
              and g.title.startswith(("reader options", "configuration options"))
              for a in g._group_actions}
    assert set(READER + CONFIGURATION) <= {f"--{d.replace('_', '-')}" for d in shared}
    dests = {a.dest for a in parsers[cmd]._actions}
    assert shared <= dests, shared - dests


@pytest.mark.parametrize("cmd", COMMANDS)
def test_every_command_parses_every_shared_option_alike(cmd, tmp_path):
    parser, _ = subparsers()
    args = parser.parse_args(argv(cmd, tmp_path, "--arg", "h:=0.4", "--trust-xacro", "--base",
                                  "b", "--platform", "p", "--loops", "l.yaml", "--closing",
                                  "frame", "--q", "0", "1", "--actuators", "A", "B", "--tol",
                                  "1e-8", "--pose", "z=0.3", "roll=0"))
    assert (args.arg, args.trust_xacro, args.base, args.platform) == (["h:=0.4"], True, "b", "p")
    assert (args.loops, args.closing, args.q, args.tol) == ("l.yaml", "frame", [0.0, 1.0], 1e-8)
    assert args.actuators == ["A", "B"] and args.pose == {"z": 0.3, "roll": 0.0}
    args = parser.parse_args(argv(cmd, tmp_path, "--no-platform", "--actuator-values", "1", "2"))
    assert args.no_platform and args.actuator_values == [1.0, 2.0]


@pytest.mark.parametrize("cmd", COMMANDS)
@pytest.mark.parametrize("extra, message", [
    (["--base", "ghost"], "the base link 'ghost' you gave is not a link of 3rps"),
    (["--q", "0"], "q has 1 values; this model needs 9"),
    (["--actuator-values", "0.1", "0.1"], "--actuator-values has 2 values for 3 actuators"),
    (["--pose", "0", "0", "nan", "0", "0", "0"], "pose must be finite"),
    (["--actuators", "Q1", "P2", "P3"], "unknown actuator 'Q1'"),
])
def test_every_command_hands_the_shared_options_to_the_library(cmd, extra, message, tmp_path,
                                                               capsys):
    # The option reaches the reader or the assembly in every command: the library's own
    # refusal of a wrong value comes back (exit 2), not an unknown option.
    assert main(argv(cmd, tmp_path, *extra)) == 2
    assert message in one_error_line(capsys)


def test_a_map_starts_from_the_configuration_options(capsys):
    # The 3-RPS assembled with its actuators P1 = P2 = P3 = 0.05 holds P2 = P3 = 0.05 (forward
    # kinematics meets the values given): the map's held coordinates take the start's values.
    start = ["--actuator-values", "0.05", "0.05", "0.05"]
    assert main(["map", "3rps", "--over", "actuators", "--axis", "P1=0.05:0.06:2", *start,
                 "--json", "--quiet"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["fixed"] == {"P2": pytest.approx(0.05), "P3": pytest.approx(0.05)}


# -- global options ---------------------------------------------------------------------------
def test_version_before_or_after_the_subcommand(capsys):
    # the version the package is built with (pyproject.toml), as installed
    want = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    for args in (["--version"], ["analyse", "--version"], ["map", "3rps", "--version"]):
        with pytest.raises(SystemExit) as exc:
            main(args)
        assert exc.value.code == 0
        assert capsys.readouterr().out == f"urdfscrew {want}\n"
    assert urdfscrew.__version__ == want


def test_debug_after_the_subcommand_shows_the_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='r'><link name='a'/><link name='a'/></robot>")
    # accepted after the subcommand (it read 'unrecognized arguments' with a traceback) ...
    assert main(["analyse", "3rps", "--no-finite", "--debug"]) == 0
    capsys.readouterr()
    # ... and honoured there as before it: the error raised, not one line
    for args in (["analyse", str(bad), "--debug"], ["--debug", "analyse", str(bad)]):
        with pytest.raises(urdfscrew.ModelError):
            main(args)
    assert main(["analyse", str(bad)]) == 1
    assert "duplicate link name 'a'" in one_error_line(capsys)


def test_quiet_before_or_after_the_subcommand(capsys):
    sweep = ["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.01", "0",
             "0", "--steps", "2", "--json"]
    for args in (["--quiet", *sweep], [*sweep, "--quiet"], ["--quiet", "analyse", "3rps",
                                                            "--no-finite", "--json"]):
        assert main(args) == 0
        json.loads(capsys.readouterr().out)


# -- one convention per option, the old spellings kept ----------------------------------------
def notes(err: str) -> list[str]:
    return [ln for ln in err.splitlines() if ln.startswith("urdfscrew: note: ")]


def test_start_q_is_the_old_spelling_of_q(capsys):
    # The 3-RPS's drawn q (all tree joints at zero: the platform at h, models/3rps/README.md)
    path = ["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.01", "0",
            "0", "--steps", "2", "--json", "--quiet"]
    q = ["0"] * 9
    assert main([*path, "--q", *q]) == 0
    new, err = capsys.readouterr()
    assert notes(err) == []
    assert main([*path, "--start-q", *q]) == 0
    old, err = capsys.readouterr()
    assert json.loads(old) == json.loads(new)
    assert notes(err) == ["urdfscrew: note: --start-q is deprecated; use --q (the configuration"
                          " the sweep starts from)"]


def test_comma_separated_actuators_are_the_old_spelling(capsys):
    # the 3-RPS actuated at its revolute joints (README): 3 DOF, fully controlled
    base = ["analyse", "3rps", "--no-finite", "--json"]
    assert main([*base, "--actuators", "R1", "R2", "R3"]) == 0
    new, err = capsys.readouterr()
    assert notes(err) == [] and json.loads(new)["actuators"] == ["R1", "R2", "R3"]
    assert main([*base, "--actuators", "R1,R2,R3"]) == 0
    old, err = capsys.readouterr()
    assert json.loads(old) == json.loads(new)
    assert notes(err) == ["urdfscrew: note: --actuators with comma-separated names is"
                          " deprecated; separate them by spaces (--actuators R1 R2 R3)"]
    assert main([*base, "--actuators", ","]) == 2
    assert "--actuators must name joints, separated by spaces" in one_error_line(capsys)


def test_draw_writes_its_png_with_plot_and_still_with_out(tmp_path, capsys):
    for opt, noted in (("--plot", []), ("--out", ["urdfscrew: note: --out is deprecated; use"
                                                  " --plot FIG.png (--out is the data a command"
                                                  " keeps)"])):
        png = tmp_path / f"{opt[2:]}.png"
        assert main(["draw", "3rpr", opt, str(png)]) == 0
        _, err = capsys.readouterr()
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert notes(err) == noted
    # the option named as the user spelled it
    assert main(["draw", "3rpr", "--out", str(tmp_path / "f.jpg")]) == 2
    assert f"--out {tmp_path / 'f.jpg'}: the output must be a .png file" in one_error_line(capsys)


def test_draw_shows_several_systems_as_view_does(tmp_path):
    # --show takes the view's systems (several); the 3-RPS has 3 limbs, whose constraint
    # wrenches are 1 force each (seed Example 10), plus its 3 platform motion twists
    import matplotlib.pyplot as plt

    mech = urdfscrew.load("3rps")
    one = urdfscrew.draw(mech, show=["limb-constraints"])
    two = urdfscrew.draw(mech, show=["limb-constraints", "platform-motions"])
    roles = [s.role for s in one.urdfscrew.screws]
    assert len(one.urdfscrew.screws) == 3 and set(roles) == {"wrench"}
    assert len(two.urdfscrew.screws) == 6
    plt.close("all")
    assert main(["draw", "3rps", "--show", "limb-constraints", "platform-motions", "--plot",
                 str(tmp_path / "f.png")]) == 0


def test_axis_is_shown_as_required(capsys):
    with pytest.raises(SystemExit):
        main(["map", "--help"])
    usage = " ".join(capsys.readouterr().out.split("\n\n")[0].split())
    assert " --axis NAME=LO:HI:N " in usage and "[--axis" not in usage


# -- missing extras and unwritable outputs, before any work -----------------------------------
@pytest.fixture
def no_work(monkeypatch):
    """Make every long computation fail loudly: the test checks it is never reached."""
    import urdfscrew.maps.workspace as workspace
    import urdfscrew.mechanism.loading as loading
    import urdfscrew.sweeps.sweeping as sweeping

    def never(*args, **kwargs):
        raise AssertionError("the work started")

    for module, name in ((sweeping, "sweep"), (workspace, "workspace_map"), (loading, "load")):
        monkeypatch.setattr(module, name, never)


@pytest.mark.parametrize("module, args, extra", [
    ("plotly", ["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.1", "0",
                "0", "--html", "{dir}/s.html"], "view"),
    ("plotly", ["map", "3rps", "--over", "actuators", "--axis", "P1=0:0.1:3", "--html",
                "{dir}/m.html"], "view"),
    ("plotly", ["view", "3rps", "--html", "{dir}/v.html"], "view"),
    ("zarr", ["map", "3rps", "--over", "actuators", "--axis", "P1=0:0.1:3", "--out",
              "{dir}/m.zarr"], "dask"),
    ("distributed", ["map", "3rps", "--over", "actuators", "--axis", "P1=0:0.1:3", "--dask"],
     "dask"),
])
def test_a_missing_extra_fails_before_any_work_with_exit_3(module, args, extra, tmp_path,
                                                          monkeypatch, no_work, capsys):
    monkeypatch.setitem(sys.modules, module, None)  # import fails as if not installed
    assert main([a.replace("{dir}", str(tmp_path)) for a in args]) == 3
    line = one_error_line(capsys)
    assert f"needs {module}, which is not installed" in line
    assert f"pip install 'urdfscrew[{extra}]'" in line
    assert list(tmp_path.iterdir()) == []


def test_a_missing_mujoco_is_exit_3(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    model = tmp_path / "m.xml"
    model.write_text("<mujoco><worldbody><body><joint type='hinge'/><geom size='.1'/></body>"
                     "</worldbody></mujoco>")
    assert main(["analyse", str(model)]) == 3
    assert "pip install 'urdfscrew[mjcf]'" in one_error_line(capsys)


@pytest.mark.parametrize("args", [
    ["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.1", "0", "0",
     "--plot", "{dir}/no/s.png"],
    ["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.1", "0", "0",
     "--csv", "{dir}/afile/s.csv"],
    ["map", "3rps", "--over", "actuators", "--axis", "P1=0:0.1:3", "--plot", "{dir}/no/m.png"],
    ["draw", "3rps", "--plot", "{dir}/no/d.png"],
    ["view", "3rps", "--html", "{dir}/no/v.html"],
])
def test_an_unwritable_output_fails_before_any_work(args, tmp_path, no_work, capsys):
    (tmp_path / "afile").write_text("x")
    assert main([a.replace("{dir}", str(tmp_path)) for a in args]) == 2
    assert "cannot write the" in one_error_line(capsys)


def test_exit_codes_are_documented():
    parser, _ = subparsers()
    text = " ".join(parser.format_help().split())
    assert "3 an optional dependency (extra) not installed" in text
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "3 when an optional dependency (an extra) is not installed" in readme


# -- the model on the standard input ----------------------------------------------------------
def stdin_run(args, text: str | bytes):
    data = text.encode() if isinstance(text, str) else text
    return subprocess.run([sys.executable, "-m", "urdfscrew", *args], input=data,
                          capture_output=True, timeout=120)


def fixtures() -> dict[str, str]:
    import closed_chain_fixtures as ccf
    import reader_fixtures as fx
    import sdf_fixtures as sx

    five = fx.five_bar()
    return {"urdf": fx.urdfscrew_text(five), "sdf": sx.mech_sdf(five),
            "xml": ccf.mjcf_text(ccf.rendered("fivebar"))}


@pytest.mark.parametrize("kind, reader", [("urdf", "urdfscrew"), ("sdf", "sdf"),
                                          ("xml", "mjcf")])
def test_a_model_on_the_standard_input_reads_as_its_file(kind, reader, tmp_path):
    # The planar five-bar: 5 revolute joints in one loop, mobility 3 (5 - 1) - 2 * 5 = 2.
    text = fixtures()[kind]
    path = tmp_path / f"five.{kind}"
    path.write_text(text)
    piped = stdin_run(["analyse", "-", "--no-finite", "--json"], text)
    assert piped.returncode == 0, piped.stderr
    from_file = stdin_run(["analyse", str(path), "--no-finite", "--json"], b"")
    d, f = json.loads(piped.stdout), json.loads(from_file.stdout)
    assert d["model"] == "<stdin>" and d["reader"] == reader
    assert d["mobility"]["mechanism"] == 2
    assert {k: v for k, v in d.items() if k != "model"} == {k: v for k, v in f.items()
                                                           if k != "model"}
    assert str(tmp_path) not in piped.stderr.decode() and "/tmp" not in piped.stdout.decode()


def test_a_xacro_on_the_standard_input_is_rendered(tmp_path):
    # A slider whose joint sits at z = 2 L (a xacro property from the argument len): with
    # len:=0.2 its platform (the slider link) is at z = 0.4 at q = 0, one translation.
    text = ("<robot name='slider' xmlns:xacro='http://www.ros.org/wiki/xacro'>"
            "<xacro:arg name='len' default='0.1'/><xacro:property name='L' value='$(arg len)'/>"
            "<link name='base'/><link name='slide'/>"
            "<joint name='P' type='prismatic'><parent link='base'/><child link='slide'/>"
            "<origin xyz='0 0 ${2*L}'/><axis xyz='0 0 1'/>"
            "<limit lower='0' upper='1' effort='1' velocity='1'/>"
            "</joint></robot>")
    res = stdin_run(["analyse", "-", "--arg", "len:=0.2", "--no-finite", "--json"], text)
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["model"] == "<stdin>" and d["mobility"]["platform"] == 1
    assert d["configuration"]["platform_pose"]["z"] == pytest.approx(0.4)


@pytest.mark.parametrize("data, phrase", [
    (b"", "<stdin>: is empty; expected a model whose root element is <robot>"),
    (b"<html><body/></html>", "<stdin>: the root element is <html>; expected <robot>"),
    (b"\x00\x01 no xml", "<stdin>: is not XML"),
])
def test_a_bad_model_on_the_standard_input_is_one_line(data, phrase):
    res = stdin_run(["analyse", "-"], data)
    assert res.returncode == 1
    lines = res.stderr.decode().splitlines()
    assert len(lines) == 1 and lines[0].startswith(PREFIX + phrase)


# -- shell completion -------------------------------------------------------------------------
def test_completion_bash_completes_commands_options_and_models(tmp_path):
    bash = shutil.which("bash")
    if bash is None:
        pytest.skip("bash is not installed")
    script = tmp_path / "urdfscrew.bash"
    res = subprocess.run([sys.executable, "-m", "urdfscrew", "completion", "bash"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    script.write_text(res.stdout)
    # the bundled models are the folders of models/ holding a .urdf.xacro of their name
    bundled = sorted(p.name for p in (ROOT / "models").iterdir()
                     if (p / f"{p.name}.urdf.xacro").is_file())

    def complete(line: str) -> list[str]:
        probe = (f"source {script}; COMP_LINE='{line}'; COMP_POINT=${{#COMP_LINE}};"
                 ' read -ra COMP_WORDS <<< "$COMP_LINE";'
                 " COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _shtab_urdfscrew;"
                 " printf '%s\\n' \"${COMPREPLY[@]}\"")
        out = subprocess.run([bash, "-c", probe], capture_output=True, text=True, timeout=60,
                             cwd=tmp_path)
        assert out.returncode == 0, out.stderr
        return sorted(set(out.stdout.split()))

    assert complete("urdfscrew ana") == ["analyse", "analyze"]
    assert complete("urdfscrew comp") == ["completion"]
    assert complete("urdfscrew map 3rps --pl") == ["--platform", "--plot"]
    assert complete("urdfscrew sweep 3rps --no-") == ["--no-platform", "--no-visuals"]
    assert complete("urdfscrew analyse 3r") == [n for n in bundled if n.startswith("3r")]
    assert complete("urdfscrew draw 3rps --sh") == ["--show"]


@pytest.mark.parametrize("shell", ["zsh", "tcsh"])
def test_completion_scripts_for_the_other_shells(shell, capsys):
    assert main(["completion", shell]) == 0
    out = capsys.readouterr().out
    assert "analyse" in out and "completion" in out
    if shell == "zsh":  # tcsh's script completes the commands and files
        assert "--no-platform" in out
    assert main(["completion", "fish-like"]) == 2


# -- the README's synopsis --------------------------------------------------------------------
OPTION = re.compile(r"(?<![\w-])--[a-z0-9][a-z0-9-]*")


def synopsis() -> dict[str, set[str]]:
    """The options of each command in the README's synopsis block.

    The block starts with the global options (``urdfscrew [--debug] ...``), then the shared
    groups (``reader options:``, ``configuration options:``, each on its lines), then one
    entry per command; ``[reader options]`` in an entry stands for that group.
    """
    text = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- synopsis -->\n```text\n(.*?)```", text, re.S)
    assert block, "the README's synopsis block (<!-- synopsis --> then ```text)"
    sections: dict[str, str] = {}
    key = None
    for line in block.group(1).splitlines():
        command = re.match(r"urdfscrew (\w+)", line)
        group = re.match(r"(reader|configuration) options", line)
        if line.startswith("urdfscrew ["):
            key = "global"
        elif command:
            key = command.group(1)
        elif group:
            key = group.group(0)
            line = line[len(key):]
        sections[key] = sections.get(key, "") + " " + line
    out: dict[str, set[str]] = {}
    for key, words in sections.items():
        options = set(OPTION.findall(words))
        for g in ("reader options", "configuration options"):
            if f"[{g}]" in words:
                options |= set(OPTION.findall(sections[g]))
        out[key] = options
    return out


def test_the_readme_synopsis_names_every_option_of_every_command():
    _, parsers = subparsers()
    documented = synopsis()
    assert documented.pop("global") == set(GLOBAL)
    assert set(READER) == documented.pop("reader options")
    assert set(CONFIGURATION) == documented.pop("configuration options")
    assert set(documented) == set(COMMANDS) | {"models", "pairs", "completion"}
    for cmd, options in documented.items():
        have = option_strings(parsers[cmd]) - {"-h", "--help", *GLOBAL}
        assert options <= have, f"{cmd}: the README names {options - have}, not accepted"
        assert have <= options, f"{cmd}: the README's synopsis lacks {have - options}"
