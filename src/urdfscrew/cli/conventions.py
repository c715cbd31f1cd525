"""The conventions every option of the command line follows, and the old spellings kept.

One convention per kind of option, the same in every subcommand:

- **lists are separated by spaces**, values and names alike: ``--q V ...``,
  ``--actuator-values V ...``, ``--actuators J1 J2 ...``, ``--show SYSTEM ...`` (a list takes
  the words up to the next option, so MODEL comes first);
- **outputs are named after what they write**: ``--plot FILE.png`` (a picture: ``draw``,
  ``sweep``, ``map``), ``--html FILE.html``, ``--csv FILE.csv``, ``--out`` the data a command
  keeps for a later run (``map``'s ``MAP.npz|MAP.zarr``), ``--json`` on the standard output;
- **``--q`` is the configuration a command starts from** (Pinocchio q: the guess that picks the
  assembly mode), in every command that reads a model;
- **global options** (``--debug``, ``--quiet``, ``--version``) go before or after the
  subcommand.

The spellings these replaced still work and print one note on stderr
(``urdfscrew: note: ... is deprecated; ...``), collected in :data:`NOTES`:
``--start-q`` (sweep) for ``--q``, ``--actuators J1,J2`` for ``--actuators J1 J2``, ``--out``
of ``draw`` for ``--plot``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

#: Deprecation notes of the running command, printed by :func:`urdfscrew.cli.main.main` once the
#: options are parsed.
NOTES: list[str] = []

#: What the exit codes mean (``--help`` of the command and README, "Errors and exit codes").
EXIT_CODES = ("0 success, 1 input or analysis failure, 2 usage error, 3 an optional dependency"
              " (extra) not installed, 130 interrupted")


class DeprecatedOption(argparse.Action):
    """An old spelling of an option: stores like the new one and records a deprecation note.

    Args (besides argparse's): ``replacement``: the new spelling, as the note gives it.
    """

    def __init__(self, option_strings, dest, replacement: str = "", **kwargs) -> None:
        self.replacement = replacement
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # noqa: D102
        NOTES.append(f"{option_string} is deprecated; use {self.replacement}")
        setattr(namespace, self.dest, values)
        setattr(namespace, f"{self.dest}_spelling", option_string)  # messages say what was typed


def add_deprecated(p: argparse.ArgumentParser, old: str, dest: str, replacement: str,
                   **kwargs) -> None:
    """Add ``old`` as a hidden spelling of the option stored in ``dest`` (same parsing).

    When it is used, ``<dest>_spelling`` holds it (:func:`spelling`), for messages.
    """
    p.add_argument(old, dest=dest, action=DeprecatedOption, replacement=replacement,
                   help=argparse.SUPPRESS, **kwargs)


def spelling(args: argparse.Namespace, dest: str, option: str) -> str:
    """How the user spelled the option stored in ``dest``: ``option``, or its old spelling."""
    return getattr(args, f"{dest}_spelling", option)


class NamesAction(argparse.Action):
    """A list of names separated by spaces (``--actuators R1 R2 R3``).

    A name holding commas is the old comma-separated form (``--actuators R1,R2,R3``): it is split
    and a deprecation note recorded. An empty string gives no names (``--actuators ''``: none).
    """

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # noqa: D102
        items = [values] if isinstance(values, str) else list(values)
        if any("," in v for v in items):
            NOTES.append(f"{option_string} with comma-separated names is deprecated; separate"
                         f" them by spaces ({option_string} {' '.join(split_names(items))})")
        setattr(namespace, self.dest, items)  # split (and checked) by common.split_joints


def split_names(items: Sequence[str]) -> list[str]:
    """The names of ``items``, each split at commas, blanks dropped."""
    return [n.strip() for v in items for n in v.split(",") if n.strip()]


def add_global_options(p: argparse.ArgumentParser, version: str, top: bool) -> None:
    """``--debug``, ``--quiet`` and ``--version``, on the main parser and on each subcommand.

    A subcommand's copies default to ``argparse.SUPPRESS``, so an option given before the
    subcommand is not reset by the subcommand's default.
    """
    g = p.add_argument_group("global options (before or after the subcommand)")
    default = {} if top else {"default": argparse.SUPPRESS}
    g.add_argument("--debug", action="store_true", help="show tracebacks on errors", **default)
    g.add_argument("--quiet", action="store_true", help="no progress bar on stderr (errors,"
                   " warnings and deprecation notes are still printed)", **default)
    g.add_argument("--version", action="version", version=f"urdfscrew {version}",
                   help="print the version of urdfscrew and exit")
