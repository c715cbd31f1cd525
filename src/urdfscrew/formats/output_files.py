"""Output files, one rule for every writer: atomic, the umask's mode, an existing folder.

A file written atomically (a temporary file beside it, renamed onto it) would keep the
temporary file's mode, 0600 (:func:`tempfile.mkstemp`); :func:`atomic_write` gives it the
mode a plain ``open(path, "w")`` gives, ``0666 & ~umask`` (0644 under the usual umask 022),
as the PNG, HTML and CSV outputs have. No writer creates a missing folder: the output's
folder must exist (:func:`missing_folder`).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable


def current_umask() -> int:
    """The process's umask, read without changing it where the system says it (Linux).

    Elsewhere it is read by setting and restoring it at once.
    """
    with contextlib.suppress(OSError, ValueError), open("/proc/self/status",
                                                        encoding="ascii") as fh:
        for line in fh:
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    mask = os.umask(0o022)  # pragma: no cover - systems without /proc/self/status
    os.umask(mask)  # pragma: no cover
    return mask  # pragma: no cover


def file_mode() -> int:
    """The mode of a new file: ``0666 & ~umask``."""
    return 0o666 & ~current_umask()


def missing_folder(path: str | os.PathLike) -> str | None:
    """The folder of ``path`` when it does not exist (or is not a folder), else None."""
    folder = os.path.dirname(os.path.abspath(os.fspath(path).rstrip("/") or os.fspath(path)))
    return None if os.path.isdir(folder) else folder


def atomic_write(path: str | os.PathLike, write: Callable[[str], None],
                 suffix: str = ".tmp") -> None:
    """``write(tmp)`` into a temporary file beside ``path``, then renamed onto it.

    The file gets the umask's mode (:func:`file_mode`); a failure removes the temporary file.

    Raises:
        OSError: the folder is missing or not writable, or the write failed.
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{os.path.basename(path)}.", suffix=suffix)
    try:
        os.close(fd)
        os.chmod(tmp, file_mode())
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
