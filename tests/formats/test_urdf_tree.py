"""Tests of urdfscrew.formats.urdf_tree: the tree checks, linear in the links, and the limits.

The limits guard Pinocchio (module docstring of urdf_tree). What was measured on this machine
(Pinocchio 4.1, 8 MB stack), and what the tests below rely on:

- ``pinocchio.buildModelFromXML`` of a chain of fixed joints segfaults from about 3 760 nested
  links on (3 761 built, 3 765 crashed; a 4 MB stack halves it): the depth limit, 1 000, leaves
  a factor 3.7;
- reading a star of N fixed links takes about 3.7e-8 N² s in Pinocchio (20 000: 15 s), and took
  as long again in our own checks before they were linear (a 20 000-link star: 31 s in
  read_description, 98 s for a 60 000-link star in the issue);
- ``model.createData()`` of a star of N revolute joints: 100: 0.06 GB, 200: 0.5 GB, 300:
  1.7 GB, 500: 7.8 GB (N³ growth).

The big inputs are generated here; every subprocess runs with a timeout.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import textwrap
import time

import pytest

import urdfscrew as us
from urdfscrew.formats.mechanism_format import read_description
from urdfscrew.formats.urdf_tree import MAX_LINKS, MAX_MOVABLE_JOINTS, MAX_TREE_DEPTH

PREFIX = "urdfscrew: error: "
LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def chain(n: int, jtype: str = "fixed", star: bool = False, tip: bool = False) -> str:
    """Links l0..ln joined l(i-1) -> li (a chain) or l0 -> li (a star) by ``jtype`` joints;
    ``tip``: one revolute joint more, from the last link (or l0 for a star) to ``tip``."""
    parts = ['<robot name="big">', '<link name="l0"/>']
    lim = LIMIT if jtype != "fixed" else ""
    for i in range(1, n + 1):
        parent = 0 if star else i - 1
        parts.append(f'<link name="l{i}"/><joint name="j{i}" type="{jtype}"><parent'
                     f' link="l{parent}"/><child link="l{i}"/><origin xyz="0 0 0.1"/>'
                     f'<axis xyz="0 0 1"/>{lim}</joint>')
    if tip:
        parent = 0 if star else n
        parts.append(f'<link name="tip"/><joint name="r" type="revolute"><parent'
                     f' link="l{parent}"/><child link="tip"/><axis xyz="0 0 1"/>{LIMIT}</joint>')
    parts.append("</robot>")
    return "\n".join(parts)


def run_cli(argv: list[str], timeout: float) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "urdfscrew", *argv], capture_output=True,
                          text=True, timeout=timeout)


def one_line(res: subprocess.CompletedProcess, code: int, *names: str) -> str:
    assert res.returncode == code, (res.returncode, res.stderr[-2000:])
    assert "Traceback" not in res.stderr
    lines = res.stderr.splitlines()
    assert len(lines) == 1, res.stderr[-2000:]
    assert lines[0].startswith(PREFIX)
    for n in names:
        assert n in lines[0], (n, lines[0])
    return lines[0]


# ------------------------------------------------------------------------------------------
# Depth: Pinocchio's reader recurses once per link
# ------------------------------------------------------------------------------------------
def test_a_5000_link_chain_is_refused_in_one_line_not_a_segfault(tmp_path):
    # 0.6 MB; Pinocchio segfaulted on it (exit -11, nothing printed). In a subprocess, so a
    # segfault fails this test instead of ending pytest. Bounds: 60 s, the file's memory.
    p = tmp_path / "chain.urdf"
    p.write_text(chain(5000))
    res = run_cli(["analyse", str(p)], timeout=60)
    one_line(res, 1, str(p), "5,000 joints deep", "from 'l0' to 'l5000'",
             f"at most {MAX_TREE_DEPTH:,}")


def test_the_depth_limit_is_accepted_and_safely_below_pinocchios_own(tmp_path):
    # A chain exactly MAX_TREE_DEPTH deep (MAX_TREE_DEPTH - 1 fixed joints, then a revolute
    # one) is analysed; one joint more is refused. Pinocchio itself builds a chain of twice the
    # limit on the default 8 MB stack (it crashes near 3 760): the limit is safely below.
    ok = tmp_path / "ok.urdf"
    ok.write_text(chain(MAX_TREE_DEPTH - 1, tip=True))
    res = run_cli(["analyse", str(ok), "--no-finite", "--json"], timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    mobility = json.loads(res.stdout)["mobility"]
    assert (mobility["platform"], mobility["type"]) == (1, "0T1R")  # the one revolute joint
    deep = tmp_path / "deep.urdf"
    deep.write_text(chain(MAX_TREE_DEPTH, tip=True))
    with pytest.raises(us.ModelError, match=f"the tree is {MAX_TREE_DEPTH + 1:,} joints deep"):
        read_description(deep.read_text(), "deep.urdf")
    soft, _ = resource.getrlimit(resource.RLIMIT_STACK)
    if soft != resource.RLIM_INFINITY and soft < 8 * 2**20:
        pytest.skip(f"stack limit {soft} bytes: below the 8 MB the margin was measured on")
    twice = tmp_path / "twice.urdf"
    twice.write_text(chain(2 * MAX_TREE_DEPTH))
    code = textwrap.dedent(f"""
        import pinocchio as pin
        m = pin.buildModelFromXML(open({str(twice)!r}).read())
        print(m.nframes)
    """)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, (res.returncode, res.stderr[-2000:])


def test_depth_counts_joints_on_the_deepest_path_of_a_branching_tree():
    # Two branches from l0: a star of 10 short ones and a chain of MAX_TREE_DEPTH + 1 (by hand:
    # the deepest link is the chain's last, MAX + 1 joints below the root).
    text = chain(10, star=True).replace("</robot>", "")
    prev = "l0"
    for i in range(MAX_TREE_DEPTH + 1):
        text += (f'<link name="c{i}"/><joint name="cj{i}" type="fixed"><parent link="{prev}"/>'
                 f'<child link="c{i}"/></joint>')
        prev = f"c{i}"
    with pytest.raises(us.ModelError) as info:
        read_description(text + "</robot>", "b.urdf")
    assert f"{MAX_TREE_DEPTH + 1:,} joints deep (from 'l0' to 'c{MAX_TREE_DEPTH}')" in str(
        info.value)


# ------------------------------------------------------------------------------------------
# Size: links (Pinocchio reads in quadratic time) and movable joints (its data grows as N³)
# ------------------------------------------------------------------------------------------
def test_a_60000_link_star_is_refused_quickly(tmp_path):
    # 98 s before (our checks quadratic, then Pinocchio's quadratic reader). Bound: 30 s for
    # the whole command (here: about 3 s, most of it parsing the 6 MB of XML).
    p = tmp_path / "star.urdf"
    p.write_text(chain(60_000, star=True))
    t0 = time.perf_counter()
    res = run_cli(["analyse", str(p)], timeout=120)
    assert time.perf_counter() - t0 < 30
    one_line(res, 1, str(p), "60,001 links", f"at most {MAX_LINKS:,}")


def test_the_tree_checks_are_linear_in_the_links():
    # A star of MAX_LINKS links (the largest accepted) is validated in well under 2 s (0.3 s
    # here; the quadratic membership tests took about 8 s for 10 000 links).
    text = chain(MAX_LINKS - 2, star=True, tip=True)
    t0 = time.perf_counter()
    desc = read_description(text, "star.urdf")
    assert time.perf_counter() - t0 < 2.0
    assert len(desc.links) == MAX_LINKS and desc.root == "l0"
    assert desc.platform == "tip"  # the leaf with the most movable joints above it


def test_one_link_more_than_the_limit_is_refused():
    with pytest.raises(us.ModelError, match=f"has {MAX_LINKS + 1:,} links; at most"):
        read_description(chain(MAX_LINKS, star=True), "star.urdf")


def test_movable_joints_beyond_the_limit_are_refused_before_pinocchio(tmp_path):
    # 500 revolute joints: Pinocchio's createData alone took 7.8 GB and 20 s (measured). The
    # refusal comes before Pinocchio: bounds 60 s and 3 GB of address space (before the limit,
    # Pinocchio ran out of it: a MemoryError traceback).
    p = tmp_path / "many.urdf"
    p.write_text(chain(500, jtype="revolute", star=True))
    code = textwrap.dedent(f"""
        import resource, sys
        resource.setrlimit(resource.RLIMIT_AS, (3 * 2**30, 3 * 2**30))
        from urdfscrew.cli.main import main
        sys.exit(main(["analyse", {str(p)!r}]))
    """)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60)
    one_line(res, 1, str(p), "500 movable joints", f"at most {MAX_MOVABLE_JOINTS}")
    at_limit = chain(MAX_MOVABLE_JOINTS, jtype="revolute", star=True)
    assert len(read_description(at_limit, "m.urdf").joints) == MAX_MOVABLE_JOINTS


# ------------------------------------------------------------------------------------------
# The linear checks keep their answers
# ------------------------------------------------------------------------------------------
def test_a_long_cycle_away_from_the_root_is_named():
    # l0 is the root; l1 -> l2 -> ... -> l800 -> l1 is a ring of 800 joints (j_i from l_i to
    # l_i+1, j800 from l800 to l1) that the root does not reach. The walk up from l1, the first
    # link off the tree in file order, goes l1, l800, l799, ..., l2 and back to l1: the cycle
    # is named through l1, with its 800 joints (j800, j799, ..., j1).
    parts = ['<robot name="ring">', '<link name="l0"/>']
    parts += [f'<link name="l{i}"/>' for i in range(1, 801)]
    for i in range(1, 801):
        child = i % 800 + 1
        parts.append(f'<joint name="j{i}" type="fixed"><parent link="l{i}"/>'
                     f'<child link="l{child}"/></joint>')
    with pytest.raises(us.ModelError) as info:
        read_description("".join(parts) + "</robot>", "ring.urdf")
    msg = str(info.value)
    assert "the joints form a cycle through link 'l1' (joints j800, j799, j798," in msg
    assert msg.count(", j") == 799 and "j2, j1)" in msg


def test_a_base_fixed_to_the_root_through_a_long_chain_is_accepted():
    # The base may be any link fixed to the root: the last of 900 fixed links (found by the
    # linear closure of fixed joints, whatever the file order of the joints).
    text = chain(900, tip=True)
    parts = text.split("\n")
    reordered = "\n".join([parts[0], parts[1], *reversed(parts[2:-1]), parts[-1]])
    desc = read_description(reordered, "c.urdf", base="l900")
    assert desc.base == "l900" and desc.platform == "tip"
