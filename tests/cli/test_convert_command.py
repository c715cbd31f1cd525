"""The ``convert`` command: any readable model written in the urdfscrew format.

The reference is the original: ``analyse`` on the converted file must print the same mobility
as on the original at the configuration convert mounted (JSON compared key by key, except the
model name and the configuration, which is the neutral one in the converted file).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import closed_chain_fixtures as ccf
import urdfscrew as us
from urdfscrew.cli.main import main


def cli(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def analysis_json(capsys, *args) -> dict:
    rc, out, err = cli(capsys, "analyse", *args, "--json", "--no-finite")
    assert rc == 0, err
    d = json.loads(out)
    for key in ("model", "configuration", "reader"):
        d.pop(key, None)
    return d


def close(a, b) -> bool:
    """Same structure and numbers to 1e-6 (the decision frame is recomputed from the file)."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(close(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, (int, float)):
        return abs(a - b) <= 1e-6 * max(1.0, abs(a))
    return a == b


@pytest.mark.parametrize("name", ["3rps", "fourbar"])
def test_convert_a_bundled_model(capsys, tmp_path, name):
    out = tmp_path / f"{name}.urdf"
    rc, text, err = cli(capsys, "convert", name, str(out))
    assert rc == 0 and err == ""
    assert text.startswith(f"wrote {out}: ")
    d_orig, d_conv = analysis_json(capsys, name), analysis_json(capsys, str(out))
    d_orig["mobility"].pop("marginal", None)
    d_conv["mobility"].pop("marginal", None)
    assert d_orig["mobility"] == d_conv["mobility"]
    if name == "fourbar":
        assert d_orig["loop_groups"] == d_conv["loop_groups"]
    else:
        assert [lb["constraint_order"] for lb in d_orig["limbs"]] == [
            lb["constraint_order"] for lb in d_conv["limbs"]]
        assert d_orig["singularity"]["text"] == d_conv["singularity"]["text"]


def test_convert_a_urdfplus_file_drawn_unassembled(capsys, tmp_path):
    # The 5-bar of closed_chain_fixtures, redrawn off its assembly and written as URDF+ (a
    # reader on main). Planar Grübler 3 (5 − 1) − 2·5 = 2: a 2-DOF platform (1T1R).
    ours = ccf.unassembled(ccf.rendered("fivebar"), ccf.TURNED["fivebar"])
    plus = tmp_path / "fivebar_plus.urdf"
    plus.write_text(ccf.urdfplus_text(ours))
    out = tmp_path / "fivebar_ours.urdf"
    rc, text, err = cli(capsys, "convert", str(plus), str(out), "--platform", "platform")
    assert rc == 0, err
    mech = us.load(str(plus), platform="platform")
    state = mech.assemble()
    conv = us.load(str(out))
    assert conv.reader == "urdfscrew" and conv.platform == "platform"
    assert np.allclose(conv.reference_q(), 0.0)
    a, b = us.analyse(mech, state, finite=False), us.analyse(conv, finite=False)
    assert (b.mobility.dof, b.mobility.motion_type) == (2, "1T1R")
    assert close(a.mobility.to_dict()["mobility"], b.mobility.to_dict()["mobility"])
    assert b.configuration.iterations == 0  # drawn mounted


@pytest.mark.parametrize(("argv", "phrase"), [
    (["{d}/out.xml"], "{d}/out.xml: the output must be a .urdf file"),
    (["{d}/no/dir/out.urdf"], "{d}/no/dir/out.urdf: cannot write the file"),
    (["{d}/out.urdf", "--base", "ghost"], "the base link 'ghost' you gave is not a link of 3rps")])
def test_convert_bad_output_or_options_one_line_exit_2(capsys, tmp_path, argv, phrase):
    rc, out, err = cli(capsys, "convert", "3rps", *[a.format(d=tmp_path) for a in argv])
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and phrase.format(d=tmp_path) in err
    assert not (tmp_path / "out.urdf").exists()
