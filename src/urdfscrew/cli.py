"""The ``urdfscrew`` command line: thin wrappers that format the library's results.

Exit codes: 0 success, 1 analysis or input failure, 2 usage error. Errors are one line on
stderr (``urdfscrew: error: ...``); ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence

from .errors import UrdfScrewError, UsageError


class _Parser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line and raise :class:`UsageError`."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{message} (see '{self.prog} --help')")


def _cmd_pairs(args: argparse.Namespace) -> int:
    from .pairs import standard_pairs

    pairs = standard_pairs(pitch=args.pitch)
    if args.json:
        print(json.dumps({"pairs": [p.to_dict() for p in pairs]}, indent=2))
        return 0
    print(
        "Kinematic pairs (axes along z through the origin; U: x then y; H pitch "
        f"{args.pitch:g}), seed §3.1"
    )
    for p in pairs:
        c = p.constraint
        print(
            f"\n{p.symbol}  {p.name}: {p.dof} DOF; constraint {c.order}-system "
            f"({c.translations} moments, {c.rotations} force directions)"
        )
        print(f"   motion:     {p.motion.name('twist')}")
        print(f"   constraint: {c.name('wrench')}")
        for line in c.describe("wrench"):
            print(f"     - {line}")
    return 0


def _cmd_models(args: argparse.Namespace) -> int:
    from .models import model_names

    names = model_names()
    if args.json:
        print(json.dumps({"models": names}, indent=2))
        return 0
    width = max(len(n) for n in names)
    for name, origin in names.items():
        print(f"{name:<{width}}  {origin}")
    return 0


def get_argument_parser() -> argparse.ArgumentParser:
    """The parser of every subcommand."""
    parser = _Parser(prog="urdfscrew", description=__doc__.splitlines()[0])
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    p = sub.add_parser("pairs", help="motion and constraint systems of R P C U S E H")
    p.add_argument("--pitch", type=float, default=0.1, help="helical pitch (default 0.1)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_pairs)
    p = sub.add_parser("models", help="list the models that can be named")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_models)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    try:
        args = get_argument_parser().parse_args(argv)
        return int(args.func(args))
    except UsageError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {exc}", file=sys.stderr)
        return 2
    except UrdfScrewError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("urdfscrew: interrupted", file=sys.stderr)
        return 130
