"""The reference reader: the urdfscrew format itself (plain URDF trees included)."""

from __future__ import annotations

import re
from dataclasses import replace

from .gazebo import with_gazebo_closures
from .mechanism_format import MechanismDescription, read_description
from .models import ModelSource
from .translation import ReadOptions, platform_choice


def accepts_urdfscrew(source: ModelSource, text: str, options: ReadOptions) -> bool:
    """The reference reader accepts every URDF (it is the fallback)."""
    return True


def read_urdfscrew(source: ModelSource, text: str, options: ReadOptions) -> MechanismDescription:
    """Read the urdfscrew format (plain URDF trees included).

    A tree without loop joints whose frames look like the closure frames of another format
    (example-parallel-robots' ``closedloop...``, onshape-to-robot's ``closing_..._1/_2``) is
    read as a tree with a warning saying so. Joints inside ``<gazebo>`` elements close loops
    (:mod:`urdfscrew.formats.gazebo`).
    """
    text, gazebo_warnings = with_gazebo_closures(text, source.name)
    desc = read_description(text, source.name, dict(options.args),
                            platform=platform_choice(options, source), base=options.base)
    if gazebo_warnings:
        desc = replace(desc, warnings=(*gazebo_warnings, *desc.warnings))
    if desc.loop_joints:
        from .epr import loops_file

        beside = loops_file(source, options)
        if beside is not None and beside.is_file():
            return replace(desc, warnings=(*desc.warnings, (
                f"{beside.name} beside the file is not used: the file closes its loops itself"
                " (<loop_joint>)"),))
        return desc
    looking = [n for n in (*desc.links, *(j.name for j in desc.joints))
               if _CLOSURE_LOOKING.match(n) and not n.endswith("_frame")]
    if not looking:
        return desc
    shown = ", ".join(looking[:4]) + (" ..." if len(looking) > 4 else "")
    return replace(desc, warnings=(*desc.warnings, (
        f"{shown} look like closure frames, but nothing says how to close them (no"
        " closure YAML beside the file: give --loops FILE.yaml): analysed as an open tree"),))


_CLOSURE_LOOKING = re.compile(r"(closedloop|closing_)", re.IGNORECASE)
