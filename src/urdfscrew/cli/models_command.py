"""``urdfscrew models``: the models that can be named."""

from __future__ import annotations

import argparse
import json


def run(args: argparse.Namespace) -> int:
    """Run ``urdfscrew models``; returns the exit code."""
    from ..formats.models import model_names

    names = model_names()
    if args.json:
        print(json.dumps({"models": names}, indent=2))
        return 0
    width = max(len(n) for n in names)
    for name, origin in names.items():
        print(f"{name:<{width}}  {origin}")
    return 0



def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``models``."""
    p = sub.add_parser("models", help="list the models that can be named")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=run)
