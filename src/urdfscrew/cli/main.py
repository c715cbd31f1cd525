"""The ``urdfscrew`` command line: thin wrappers that format the library's results.

Exit codes: 0 success, 1 analysis or input failure, 2 usage error (an output that cannot be
written included, the standard output too), 3 an optional dependency (an extra: plotly, zarr,
Dask, MuJoCo) not installed, 130 interrupted (Ctrl-C). Errors are one line on stderr
(``urdfscrew: error: ...``); ``--debug`` shows the traceback instead. ``sweep`` exits 0 only
when every sample was assembled; otherwise 1, after writing the whole report. Warnings and
deprecation notes (:mod:`urdfscrew.cli.conventions`) are printed once the command has run, so
a failure stays one line.

Global options (``--debug``, ``--quiet``, ``--version``) go before or after the subcommand.
MODEL ``-`` reads the model from the standard input
(:func:`~urdfscrew.cli.common.model_from_stdin`).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import tempfile
from collections.abc import Sequence

from ..errors import MissingDependency, UrdfScrewError, UsageError, one_line
from ..screws import rank_decisions
from . import (
    analyse_command,
    completion_command,
    convert_command,
    draw_command,
    map_command,
    models_command,
    pairs_command,
    sweep_command,
    view_command,
)
from .common import STDIN_NAME, WARNINGS, Parser, model_from_stdin
from .conventions import EXIT_CODES, NOTES, add_global_options


def package_version() -> str:
    """The installed version of urdfscrew (its package metadata, from pyproject.toml)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("urdfscrew")
    except PackageNotFoundError:  # pragma: no cover - run from a source tree not installed
        return "unknown (not installed)"


def get_argument_parser() -> argparse.ArgumentParser:
    """The parser of every subcommand."""
    parser = Parser(prog="urdfscrew",
                    description="Screw-theory mobility, constraint and singularity analysis of"
                    " URDF mechanisms. Exit codes: " + EXIT_CODES + ".")
    version = package_version()
    add_global_options(parser, version, top=True)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for command in (pairs_command, analyse_command, sweep_command, map_command, draw_command,
                    convert_command, view_command, models_command, completion_command):
        command.add_parser(sub)
    for p in {id(p): p for p in sub.choices.values()}.values():  # aliases share a parser
        add_global_options(p, version, top=False)
    sub.choices["completion"].set_defaults(root_parser=parser)  # the script describes it all
    return parser


#: The environment variables by which a user sets the BLAS threads (then left to them).
BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                         "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS")


def blas_threads() -> contextlib.AbstractContextManager:
    """One BLAS thread while a command runs, unless the environment sets the thread count.

    The screw systems are 6-column matrices: BLAS threads cost more than they give on them
    (a 3-RPS sweep of 2 000 samples took 1.70 s with OpenBLAS's default threads and 1.39 s with
    one, on 2 loaded cores). A context manager (threadpoolctl), so that :func:`main` called
    from Python leaves the caller's setting as it found it.
    """
    if any(v in os.environ for v in BLAS_THREAD_VARIABLES):
        return contextlib.nullcontext()
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    with blas_threads(), tempfile.TemporaryDirectory(prefix="urdfscrew-") as folder:
        return _run(argv, folder, [], debug)  # MODEL '-' is written into the folder


def _shown(exc: BaseException | str, stdin_model: list[str]) -> str:
    """The one line of a message, a model read from the standard input named as such.

    Its temporary file reads ``<stdin>``, the folder it was written to ``<stdin folder>`` (a
    relative include of a model on the standard input is not found: it has no folder).
    """
    text = one_line(exc)
    for path in stdin_model:
        folder = os.path.dirname(path)
        for p in dict.fromkeys((path, os.path.realpath(path))):
            text = text.replace(p, STDIN_NAME)
        for f in dict.fromkeys((folder, os.path.realpath(folder))):
            text = text.replace(f, f"{STDIN_NAME[:-1]} folder>")
    return text


def _run(argv: list[str], folder: str, stdin_model: list[str], debug: bool) -> int:
    try:
        WARNINGS.clear()
        NOTES.clear()
        args = get_argument_parser().parse_args(argv)
        rank_decisions.environment_backend()  # a bad URDFSCREW_KERNELS fails every command
        if getattr(args, "model", None) == "-":
            args.model = model_from_stdin(folder)
            args.model_name = STDIN_NAME
            stdin_model.append(args.model)
        code = int(args.func(args))
        sys.stdout.flush()  # a report that cannot be written fails here, not at exit
        for line in dict.fromkeys(NOTES):
            print(f"urdfscrew: note: {one_line(line)}", file=sys.stderr)
        for line in dict.fromkeys(WARNINGS):
            print(f"urdfscrew: warning: {_shown(line, stdin_model)}", file=sys.stderr)
        return code
    except UsageError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {_shown(exc, stdin_model)}", file=sys.stderr)
        return 2
    except MissingDependency as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {_shown(exc, stdin_model)}", file=sys.stderr)
        return 3
    except UrdfScrewError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {_shown(exc, stdin_model)}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:
        # Every file a command writes should report its own failures (a UsageError naming
        # it). An OSError that names a file is one that did not: say which, an input/output
        # failure (1). One without a file is the standard output refusing the report (2).
        if debug:
            raise
        if getattr(exc, "filename", None):
            print(f"urdfscrew: error: {exc.filename}: {exc.strerror or exc}", file=sys.stderr)
            return 1
        print(f"urdfscrew: error: cannot write the standard output: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("urdfscrew: interrupted", file=sys.stderr)
        return 130
