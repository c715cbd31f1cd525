"""The ``urdfscrew`` command line: thin wrappers that format the library's results.

Exit codes: 0 success, 1 analysis or input failure, 2 usage error (an output that cannot be
written included, the standard output too), 130 interrupted (Ctrl-C). Errors are one line on
stderr (``urdfscrew: error: ...``); ``--debug`` shows the traceback instead. ``sweep`` exits 0
only when every sample was assembled; otherwise 1, after writing the whole report.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from ..errors import UrdfScrewError, UsageError, one_line
from ..screws import rank_decisions
from . import (
    analyse_command,
    convert_command,
    draw_command,
    map_command,
    models_command,
    pairs_command,
    sweep_command,
    view_command,
)
from .common import WARNINGS, Parser


def get_argument_parser() -> argparse.ArgumentParser:
    """The parser of every subcommand."""
    parser = Parser(prog="urdfscrew",
                    description="Screw-theory mobility, constraint and singularity analysis of"
                    " URDF mechanisms. Exit codes: 0 success, 1 input or analysis failure,"
                    " 2 usage error.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for command in (pairs_command, analyse_command, sweep_command, map_command, draw_command,
                    convert_command, view_command, models_command):
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    try:
        WARNINGS.clear()
        args = get_argument_parser().parse_args(argv)
        rank_decisions.environment_backend()  # a bad URDFSCREW_KERNELS fails every command
        code = int(args.func(args))
        sys.stdout.flush()  # a report that cannot be written fails here, not at exit
        for line in dict.fromkeys(WARNINGS):
            print(f"urdfscrew: warning: {one_line(line)}", file=sys.stderr)
        return code
    except UsageError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except UrdfScrewError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {one_line(exc)}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:
        # Every file a command writes reports its own failures (a UsageError naming it): an
        # OSError reaching here is the standard output refusing the report (a full disk).
        if debug:
            raise
        print(f"urdfscrew: error: cannot write the standard output: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("urdfscrew: interrupted", file=sys.stderr)
        return 130
