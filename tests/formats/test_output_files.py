"""Outputs honour the umask and never create a folder (issue 27 §2).

POSIX: a file created by ``open(path, "w")`` gets ``0666 & ~umask``; an atomic write (a
temporary file renamed) must end with that mode too, not the temporary file's 0600.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import textwrap

import pytest

from urdfscrew.errors import UsageError
from urdfscrew.formats.output_files import atomic_write, file_mode, missing_folder
from urdfscrew.maps.storage import open_store


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def _run(code: str, cwd, umask: int) -> None:
    subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=cwd, check=True,
                   timeout=60, preexec_fn=lambda: os.umask(umask))


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o077])
def test_an_atomic_write_gets_the_mode_of_a_plain_open(tmp_path, umask):
    _run("""
        from urdfscrew.formats.output_files import atomic_write
        atomic_write("a.bin", lambda tmp: open(tmp, "wb").write(b"x"))
        open("b.bin", "w").write("x")
    """, tmp_path, umask)
    assert _mode(tmp_path / "a.bin") == 0o666 & ~umask
    assert _mode(tmp_path / "b.bin") == 0o666 & ~umask


def test_file_mode_reads_the_umask_without_changing_it():
    mask = os.umask(0o022)
    os.umask(mask)
    assert file_mode() == 0o666 & ~mask
    after = os.umask(mask)
    os.umask(after)
    assert after == mask


def test_every_output_honours_the_umask(tmp_path):
    # the CLI's writers (the atomic .npz and .urdf, the CSV, the PNG), under umask 027:
    # rw-r----- (0640)
    _run("""
        from urdfscrew.cli.main import main
        assert main(["convert", "fourbar", "f.urdf"]) == 0
        assert main(["map", "3rrr", "--over", "actuators", "--axis", "R1_base=0:0.1:2",
                     "--fix", "R2_base=0", "--fix", "R3_base=0", "--out", "m.npz",
                     "--quiet"]) == 0
        assert main(["sweep", "3rpr", "--from-actuators", "0.3", "0.3", "0.3",
                     "--to-actuators", "0.31", "0.3", "0.3", "--steps", "2", "--csv", "s.csv",
                     "--plot", "s.png", "--quiet"]) == 0
    """, tmp_path, 0o027)
    for name in ("f.urdf", "m.npz", "s.csv", "s.png"):
        assert _mode(tmp_path / name) == 0o640, name


def test_a_failed_atomic_write_leaves_nothing(tmp_path):
    def fail(tmp):
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError):
        atomic_write(tmp_path / "x.npz", fail)
    assert list(tmp_path.iterdir()) == []


def test_a_map_store_refuses_a_missing_folder_and_creates_none(tmp_path):
    out = tmp_path / "missing" / "m.npz"
    assert missing_folder(out) == str(tmp_path / "missing")
    with pytest.raises(UsageError, match="does not exist"):
        open_store(str(out), {"axes": []})
    assert not (tmp_path / "missing").exists()


def test_write_urdf_refuses_a_missing_folder(tmp_path):
    from urdfscrew.mechanism.urdf_writer import write_urdf

    with pytest.raises(UsageError, match="does not exist"):
        write_urdf("<robot/>", tmp_path / "missing" / "m.urdf")
    assert not (tmp_path / "missing").exists()
