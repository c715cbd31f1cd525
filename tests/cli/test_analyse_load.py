"""``analyse --load``: efforts in text (with units) and JSON; the transmission line; errors.

Hand values: the 3-RPS at its symmetric home pose (rb 0.3, rp 0.15, h 0.35) holds 30 N down
with 10 / sin β N in each leg, sin β = h / √((rb − rp)² + h²) (tests/analysis/test_statics.py).
"""

from __future__ import annotations

import json
import math

import pytest

from urdfscrew.cli.main import main

EACH = 10 / (0.35 / math.hypot(0.15, 0.35))


def cli(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_text_gives_the_efforts_with_units_and_the_transmission_line(capsys):
    rc, out, _ = cli(capsys, "analyse", "3rps", "--no-finite", "--load", "0", "0", "-30", "0",
                     "0", "0")
    assert rc == 0
    assert f"actuator efforts: P1 {EACH:.4g} N, P2 {EACH:.4g} N, P3 {EACH:.4g} N" in out
    assert "transmission (power coefficients" in out and "LTI" in out


def test_json_holds_statics_and_transmission(capsys):
    rc, out, _ = cli(capsys, "analyse", "3rps", "--no-finite", "--json", "--load", "0", "0",
                     "-30", "0", "0", "0", "--load-point", "0", "0", "0.35")
    d = json.loads(out)
    assert rc == 0 and d["statics"]["balanced"]
    assert d["statics"]["efforts"] == pytest.approx([EACH] * 3, rel=1e-9)
    assert d["transmission"]["input"] == pytest.approx([1.0] * 3)


@pytest.mark.parametrize("args", [["--actuators", "", "--load", "0", "0", "1", "0", "0", "0"],
                                  ["--load-point", "0", "0", "0"],
                                  ["--load", "nan", "0", "0", "0", "0", "0"],
                                  ["--load", "0", "0", "1", "0", "0", "0", "--load-point", "inf",
                                   "0", "0"]])
def test_load_errors_are_one_line_usage_errors(capsys, args):
    rc, out, err = cli(capsys, "analyse", "3rps", "--no-finite", *args)
    assert rc == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("urdfscrew: error: ")
    assert "load" in lines[0]
