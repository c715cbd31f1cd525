"""Tests of urdfscrew.errors: the exception tree and one-line messages."""

from __future__ import annotations

import pytest

import urdfscrew as us
from urdfscrew.errors import one_line

# Every character str.splitlines() splits on (Python's documentation of str.splitlines), and
# the terminal controls a hostile name could carry: ESC (colours, titles), NUL, DEL, C1 codes,
# and the bidirectional overrides that reorder what a terminal shows.
LINE_BREAKS = "\n\r\v\f\x1c\x1d\x1e\x85\u2028\u2029"
CONTROLS = "\x00\x07\x08\x1b\x7f\x9b\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"


@pytest.mark.parametrize("char", list(LINE_BREAKS + CONTROLS + "\t"))
def test_one_line_escapes_every_line_break_and_control_character(char):
    out = one_line(f"a{char}b")
    assert out.startswith("a\\") and out.endswith("b") and len(out) > 3
    assert char not in out and len(out.splitlines()) == 1 and out.isprintable()


def test_one_line_spells_the_usual_escapes_as_python_does():
    assert one_line("x\ny\rz\t.") == "x\\ny\\rz\\t."
    assert one_line("esc\x1b[31m") == "esc\\x1b[31m"
    assert one_line("rlo\u202egnp") == "rlo\\u202egnp"


def test_one_line_keeps_printable_text_and_is_idempotent():
    text = "C:\\models\\a b: é 中 ✓ 'quoted' [x] {y}"
    assert one_line(text) == text
    hostile = "a\n\x1b[2Jb\u2028c"
    assert one_line(one_line(hostile)) == one_line(hostile)


def test_every_urdfscrew_error_is_one_line():
    # the message keeps its data (args), what str() shows is escaped
    exc = us.ModelError("link 'x\nTraceback (most recent call last):' is bad", "m.urdf")
    assert str(exc) == "m.urdf: link 'x\\nTraceback (most recent call last):' is bad"
    for cls in (us.UsageError, us.AnalysisError, us.AssemblyError, us.ScrewError):
        assert str(cls("one\ntwo\x1b")) == "one\\ntwo\\x1b"
