"""``urdfscrew models``: the models that can be named."""

from __future__ import annotations

import argparse

from .json_output import print_json


def run(args: argparse.Namespace) -> int:
    """Run ``urdfscrew models``; returns the exit code."""
    from ..formats.models import model_names

    names = model_names()
    loops = robot_loops(names)
    if args.json:
        print_json({"models": names, "loops": loops})
        return 0
    width = max(len(n) for n in names)
    for name, origin in names.items():
        print(f"{name:<{width}}  {origin}{loop_words(name, loops.get(name, []))}")
    return 0


def robot_loops(names: dict[str, str]) -> dict[str, list[str] | None]:
    """The loop joints each example-robot-data robot declares, by name (robots with some).

    A robot's file is read (not built) only when it may declare loops
    (:func:`urdfscrew.formats.example_robots.declares_loops`: an SDF, a URDF with
    ``<loop_joint>`` or Gazebo joints); None for a file the reader refuses.
    """
    from ..errors import UrdfScrewError
    from ..formats.example_robots import declares_loops
    from ..formats.models import example_robots, read_model_text, resolve_model
    from ..formats.registry import ReadOptions, read

    out: dict[str, list[str] | None] = {}
    for name, robot in example_robots().items():
        if name not in names or robot.alias_of is not None:
            continue
        try:
            source = resolve_model(name)
            text = read_model_text(source)
            if declares_loops(text, robot.is_sdf):
                found = [lj.name for lj in read(source, text, ReadOptions()).loop_joints]
                if found:
                    out[name] = found
        except UrdfScrewError:
            out[name] = None
    for name, robot in example_robots().items():
        if robot.alias_of in out and name in names:
            out[name] = out[robot.alias_of]
    return out


def loop_words(name: str, loops: list[str] | None) -> str:
    """``"; 4 loops: a, b, c, d"`` for a robot's loops ("" without; None: refused)."""
    if loops is None:
        return f"; the reader refuses it ('urdfscrew analyse {name}' says why)"
    if not loops:
        return ""
    shown = ", ".join(loops[:4]) + (", ..." if len(loops) > 4 else "")
    return f"; {len(loops)} loop{'s' if len(loops) != 1 else ''}: {shown}"



def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``models``."""
    p = sub.add_parser("models", help="list the models that can be named")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=run)
